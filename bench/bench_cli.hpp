#pragma once
// What every benchmark's main() shares: the one option (`--quick`) and the machine's load, which
// the tables quote because the machines here are shared (a busy neighbour halves what two threads
// can do).
#include <fmt/core.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

namespace sift::bench {

// true for `NAME --quick`, false for `NAME`; anything else prints the usage and exits with 2.
inline bool quick_flag(int argc, char** argv, const char* name) {
  bool quick = false;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--quick") == 0) {
      quick = true;
    } else {
      fmt::print(stderr, "usage: {} [--quick] [--write-docs]\n", name);
      std::exit(2);
    }
  }
  return quick;
}

// The 1-minute load average.
inline std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  in >> one;
  return one.empty() ? "?" : one;
}

}  // namespace sift::bench
