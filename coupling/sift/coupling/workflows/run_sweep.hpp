#pragma once
// `sift sweep`'s work, on every MPI rank (or alone): validate every run of the study, skip those
// already complete, spread the rest over the ranks (each a run_case into DIR/NAME.h5), then
// summarise on rank 0 into DIR/summary.h5, DIR/summary.md and DIR/plots/.
#include <cstddef>
#include <string>

namespace sift::coupling {

struct SweepOptions {
  std::string output_dir;  // where the run files and the summary go ("" = SWEEP stem + "_sweep")
  int threads = 0;         // OpenMP threads per rank (0: the sweep file's threads_per_rank)
  bool quiet = false;
  bool reports = false;    // each run's PNG report as well as the sweep's summary plots
  bool dry_run = false;    // validate, list the runs with their estimated cost, start nothing
};

struct SweepResult {
  enum class Status {
    planned,      // dry run: `text` lists the runs and their estimated cost
    summarised,   // rank 0 after all runs: `text` is the summary table
    interrupted,  // a run was interrupted (signal); the same command resumes
    helper_rank,  // a rank other than 0, its share done (rank 0 summarises)
    refused,      // a rank other than 0 whose rank 0 reports bad input (and exits 2)
  };
  Status status = Status::planned;
  std::string text;
  std::string summary_h5;
  std::size_t runs = 0, complete = 0, failed = 0, verdict_failed = 0;
};

SweepResult run_sweep(const std::string& sweep_file, const SweepOptions& o);

}  // namespace sift::coupling
