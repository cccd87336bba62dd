#pragma once
// The commands of `sift`: each calls one workflow of coupling/ (coupling/workflows/), prints
// what it returns to `out` and picks the exit code (exit_codes.hpp). Errors propagate to
// sift_main.cpp, which maps them to exit codes 2 and 3.
#include <cstdio>
#include <string>
#include <vector>

#include "sift/coupling/workflows/coarse_grain.hpp"
#include "sift/coupling/workflows/run_case.hpp"
#include "sift/coupling/workflows/run_crosscheck.hpp"
#include "sift/coupling/workflows/run_sweep.hpp"

namespace sift::cli {

// `sift check CASE`: the derived quantities and the resolved case.
int check_command(const std::string& case_path, const std::vector<std::string>& sets, std::FILE* out);
// `sift check --keys`: the reference of every case key.
int keys_command(std::FILE* out);
// `sift run CASE`: the summary; 0 pass, 1 the verdict failed.
int run_command(const coupling::Case& c, const coupling::RunCaseOptions& o, std::FILE* out);
// `sift pde CASE`: the solver's cost and the error table against the exact solution.
int pde_command(const coupling::Case& c, const coupling::OutputOptions& o, std::FILE* out);
// `sift cg RUN.h5` or `sift cg --from FORMAT ...` (foreign set).
int cg_command(const std::string& run_file, const std::vector<std::string>& sets,
               const coupling::OutputOptions& o, std::FILE* out);
int cg_from_command(const coupling::ForeignRun& run, const coupling::OutputOptions& o, std::FILE* out);
// `sift sweep SWEEP`: 0 all runs complete with passing verdicts, 1 some verdict failed, 3 some
// run failed or the sweep was interrupted (rerun it to resume).
int sweep_command(const std::string& sweep_file, const coupling::SweepOptions& o, std::FILE* out);
// `sift crosscheck CASE`: 0 the engines agree, 1 they do not.
int crosscheck_command(const coupling::CrosscheckOptions& o, std::FILE* out);

}  // namespace sift::cli
