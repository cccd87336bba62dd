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
// `more` lists a benchmark's other options for the usage line.
inline bool quick_flag(int argc, char** argv, const char* name, const char* more = "") {
  bool quick = false;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--quick") == 0) {
      quick = true;
    } else {
      fmt::print(stderr, "usage: {} [--quick] [--write-docs]{}\n", name, more);
      std::exit(2);
    }
  }
  return quick;
}

// Removes `NAME VALUE` from argv, so that quick_flag never sees it, and returns VALUE ("" when
// the option is not given).
inline std::string take_value_option(int& argc, char** argv, const char* name) {
  std::string value;
  int out = 1;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], name) == 0 && k + 1 < argc) {
      value = argv[++k];
      continue;
    }
    argv[out++] = argv[k];
  }
  argc = out;
  return value;
}

// Removes the flag `name` from argv and returns whether it was there.
inline bool take_flag(int& argc, char** argv, const char* name) {
  bool found = false;
  int out = 1;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], name) == 0) {
      found = true;
      continue;
    }
    argv[out++] = argv[k];
  }
  argc = out;
  return found;
}

// The 1-minute load average.
inline std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  in >> one;
  return one.empty() ? "?" : one;
}

}  // namespace sift::bench
