#pragma once
// `sift run`'s work: DEM (sift's engine or LAMMPS) with on-the-fly coarse-graining -> fits ->
// seeded PDE -> comparison -> verdict, into one run file and its report folder, with checkpoints
// from which `resume` continues bitwise.
#include <string>

#include "sift/coupling/case/case.hpp"
#include "sift/coupling/workflows/output_options.hpp"

namespace sift::coupling {

struct RunCaseOptions : OutputOptions {
  bool resume = false;     // continue from the checkpoint of an interrupted run
  std::string report_dir;  // "" = OUTPUT stem + "_report"
  bool plots = true;       // draw the report's PNGs (a sweep leaves them to its summary)
  int ranks = 0;           // MPI ranks of LAMMPS (dem.engine = "lammps"); 0 = 1
  // How this caller starts an interrupted run over, for the messages that refuse to resume it
  // (a changed case, a corrupted checkpoint): sift run's --force; a sweep names the point's files.
  std::string start_over = "start over with --force instead of --resume";
  // How this caller continues an interrupted run, for the message of an interrupt.
  std::string how_to_continue = "continue with --resume";
};

struct CaseResult {
  std::string summary;  // Markdown, as in the report folder's summary.md
  bool pass = false;    // a steady flow whose seeded PDE passes [verify] (or a one-species run)
};

CaseResult run_case(const Case& c, const RunCaseOptions& o);

}  // namespace sift::coupling
