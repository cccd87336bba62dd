#include <fmt/core.h>

#include "commands/commands.hpp"
#include "commands/exit_codes.hpp"

namespace sift::cli {

int sweep_command(const std::string& sweep_file, const coupling::SweepOptions& o, std::FILE* out) {
  using Status = coupling::SweepResult::Status;
  const coupling::SweepResult r = coupling::run_sweep(sweep_file, o);
  switch (r.status) {
    case Status::planned:
      fmt::print(out, "{}", r.text);
      return exit_ok;
    case Status::helper_rank:
      return exit_ok;
    // Rank 0 reports the error and exits with exit_usage, which is the job's status. A helper
    // rank exiting non-zero first made mpirun kill rank 0 before it had printed the error.
    case Status::refused:
      return exit_ok;
    case Status::interrupted:
      fmt::print(stderr, "sweep: interrupted; {} of {} runs complete. Run the same command again "
                         "to resume (complete runs are skipped, unfinished ones continue from "
                         "their checkpoints).\n",
                 r.complete, r.runs);
      return exit_failed_run;
    case Status::summarised:
      break;
  }
  fmt::print(out, "{}\nsummary: {}\n", r.text, r.summary_h5);
  // The last line says what the exit status means: under mpirun a non-zero status is followed by
  // the launcher's own banner, which reads like a crash (docs/sweep.md).
  const int status = r.failed > 0 ? exit_failed_run : r.verdict_failed > 0 ? exit_verdict : exit_ok;
  fmt::print(out, "sweep: {} runs, {} complete, {} failed, {} verdict(s) failed, exit {}\n", r.runs,
             r.complete, r.failed, r.verdict_failed, status);
  std::fflush(out);
  return status;
}

}  // namespace sift::cli
