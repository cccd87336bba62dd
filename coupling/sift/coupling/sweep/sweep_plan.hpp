#pragma once
// A parameter study read from SWEEP.toml: a base case, fixed overrides ([set]) and axes ([axes])
// whose Cartesian product gives the runs. Every run's case is read and validated when the plan is
// made, so a bad value stops the sweep before any run starts.
//
//   base = "demo.toml"                 # relative to the sweep file
//   threads_per_rank = 1               # OpenMP threads of each run (dem.threads)
//   [set]
//   "dem.t_end" = 300.0
//   [axes]
//   "dem.size_ratio" = [1.5, 2.0, 2.5]
//   "dem.seed" = [1, 2, 3]
#include <string>
#include <vector>

#include "sift/coupling/case/case.hpp"

namespace sift::coupling::sweep {

// The most runs one sweep may plan: every run's case is read and checked when planning (about a
// millisecond each), and a study larger than this is several studies.
inline constexpr std::size_t max_sweep_runs = 10000;

struct Axis {
  std::string key;                  // dotted case key
  std::vector<std::string> values;  // each as TOML text, ready for `--set key=value`
  std::vector<double> numbers;      // the same values as numbers (NaN where not numeric)
  int line = 0;                     // where the axis is in the sweep file
};

struct Point {
  std::size_t index = 0;
  std::vector<std::size_t> at;         // index into each axis' values
  std::vector<std::string> overrides;  // [set] then the axis values, as `key=value`
  std::string name;                    // file stem of the run: "003-size_ratio-2.0-seed-1"
  Case resolved;                       // the validated case of this run
};

struct Plan {
  std::string sweep_file;
  std::string base;  // path of the base case
  int threads_per_rank = 1;
  std::vector<std::string> fixed;  // [set] as `key=value`
  std::vector<Axis> axes;
  std::vector<Point> points;
};

// Reads and validates the sweep; `threads_override` > 0 replaces threads_per_rank. Throws
// ConfigError naming the sweep file, line, key and value (or the base case's own error).
Plan read_plan(const std::string& sweep_file, int threads_override = 0);

// The axis a summary plots against: dem.size_ratio if swept, else the first axis that is not
// dem.seed; -1 when the only axis is the seed (or there is none).
int abscissa_axis(const Plan& p);
// The axis whose spread is the error bar: dem.seed if swept, else -1.
int seed_axis(const Plan& p);

}  // namespace sift::coupling::sweep
