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

// The host in a few words, for the tables: the CPU's model, family and model numbers, its
// widest SIMD (the DEM's loops run at half width without AVX-512) and the CPUs it has.
// Numbers from two hosts do not compare; the tables say which one they come from.
inline std::string host_description() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, name = "unknown CPU", family = "?", model = "?", simd = "no AVX2";
  int cpus = 0;
  auto value = [](const std::string& l) {
    const auto c = l.find(':');
    return c == std::string::npos ? std::string() : l.substr(l.find_first_not_of(' ', c + 1));
  };
  while (std::getline(in, line)) {
    if (line.rfind("processor", 0) == 0) ++cpus;
    if (cpus != 1) continue;  // the first CPU's fields stand for all
    if (line.rfind("model name", 0) == 0) name = value(line);
    else if (line.rfind("cpu family", 0) == 0) family = value(line);
    else if (line.rfind("model", 0) == 0) model = value(line);
    else if (line.rfind("flags", 0) == 0)
      simd = line.find(" avx512f") != std::string::npos ? "AVX-512"
             : line.find(" avx2") != std::string::npos ? "AVX2, no AVX-512"
                                                       : "no AVX2";
  }
  return fmt::format("{} (family {}, model {}), {}, {} CPUs", name, family, model, simd, cpus);
}

}  // namespace sift::bench
