#pragma once
// The commands behind `sift run | pde | cg | sweep`: each takes a resolved case (or a run file)
// and returns the process exit code (0 success, 1 failed verdict). Bad input throws ConfigError
// or IoError; apps/ maps those to exit code 2.
#include <cstdio>
#include <string>
#include <vector>

#include "sift/coupling/case/case.hpp"

namespace sift::coupling {

struct JobOptions {
  std::string output;      // run file path (NAME.h5)
  bool force = false;      // overwrite an existing output
  bool quiet = false;      // no progress line
  bool resume = false;     // continue from the checkpoint of an interrupted run
  std::string report_dir;  // `sift run`: report folder ("" = OUTPUT stem + "_report")
  std::FILE* out = stdout; // where tables and summaries go
};

int run_pde_job(const Case& c, const JobOptions& o);
int run_case_job(const Case& c, const JobOptions& o);
int run_cg_job(const std::string& run_file, const std::vector<std::string>& sets,
               const JobOptions& o);
int run_sweep_job(const std::string& sweep_file, int argc, char** argv);

// Derived quantities `sift check` prints above the resolved case: scale factors, time steps,
// step count, stiffness, estimated wall time.
std::string case_summary(const Case& c);

}  // namespace sift::coupling
