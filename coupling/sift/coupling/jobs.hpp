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
  bool plots = true;       // `sift run`: draw the report's PNGs (a sweep leaves them to its summary)
  int ranks = 0;           // `sift run --ranks R`: MPI ranks of LAMMPS (dem.engine = "lammps"); 0 = 1
  std::FILE* out = stdout; // where tables and summaries go
};

int run_pde_job(const Case& c, const JobOptions& o);
int run_case_job(const Case& c, const JobOptions& o);
int run_cg_job(const std::string& run_file, const std::vector<std::string>& sets,
               const JobOptions& o);
struct SweepOptions {
  std::string output_dir;  // where the run files and the summary go ("" = SWEEP stem + "_sweep")
  int threads = 0;         // OpenMP threads per rank (0: the sweep file's threads_per_rank)
  bool quiet = false;
  bool reports = false;    // each run's PNG report as well as the sweep's summary plots
  bool dry_run = false;    // validate, list the runs with their estimated cost, start nothing
  std::FILE* out = stdout;
};
// `sift sweep`, on every MPI rank (or alone): 0 all runs complete with passing verdicts, 1 some
// verdict failed, 3 some run failed or the sweep was interrupted (rerun it to resume).
int run_sweep_job(const std::string& sweep_file, const SweepOptions& o);

struct CrosscheckOptions {
  std::string case_path;
  std::vector<std::string> sets;         // --set, both engines
  std::vector<std::string> lammps_sets;  // --set-lammps: the LAMMPS side only (a test that the
                                         // comparison can fail)
  int seeds = 1;                         // realisations per engine: dem.seed, seed + 1, ...
  int ranks = 1;                         // MPI ranks of each LAMMPS run
  std::string output_dir;                // "" = CASE stem + "_crosscheck"
  bool quiet = false;
  bool plots = true;
  std::FILE* out = stdout;
};
// `sift crosscheck`: 0 the engines agree, 1 they do not (coupling/crosscheck/comparison.hpp).
int run_crosscheck_job(const CrosscheckOptions& o);

// Derived quantities `sift check` prints above the resolved case: scale factors, time steps,
// step count, stiffness, estimated wall time.
std::string case_summary(const Case& c);
// The DEM's work and wall time on this machine class: steps and neighbour-list builds counted,
// at measured costs (docs/performance.md).
struct DemWork {
  double steps = 0, builds = 0, seconds = 0;
};
DemWork estimated_dem_work(const Case& c);

}  // namespace sift::coupling
