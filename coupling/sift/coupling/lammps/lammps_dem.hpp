#pragma once
// `sift run` with dem.engine = "lammps": the case's scene and contact law as a LAMMPS data file
// and input decks (lammps_deck.hpp), run by `lmp` in segments of one cg.windows.length each;
// after each segment its dumps go through the same coarse-graining as sift's own frames
// (lammps_reader, to_frame, CgAccumulator) and are removed, and a checkpoint names the LAMMPS
// restart file the next segment starts from, so that --resume continues an interrupted run.
#include <atomic>
#include <string>

#include "sift/coupling/case/case.hpp"
#include "sift/cg/accumulator.hpp"
#include "sift/coupling/pipeline/dem_record.hpp"
#include "sift/coupling/pipeline/overlap_record.hpp"

namespace sift::coupling::lammps {

struct RunOptions {
  int ranks = 1;
  bool quiet = false;
  bool resume = false;
  std::string work_dir;    // data file, decks, logs, dumps and restart files
  std::string checkpoint;  // NAME.ckpt.h5
  std::string run_id;      // the run file's, written into each checkpoint (RunFile::run_id)
  std::string how_to_continue = "continue with --resume";  // said after an interrupt
  const std::atomic<int>* stop = nullptr;  // set by SIGINT/SIGTERM
};

// The folder beside the run file: OUT.h5 -> OUT.lammps
std::string work_dir_for(const std::string& run_file);

// Throws ConfigError (exit 2) naming dem.engine when lmp cannot be found.
std::string require_lmp();

// Runs the DEM and feeds every sample to `acc` and every frame's largest overlap to `overlap`.
// Throws SimulationError when LAMMPS fails (with its log's error), Interrupted after a signal.
DemRecord run_dem(const Case& c, const RunOptions& o, cg::CgAccumulator& acc,
                  OverlapRecord& overlap);

}  // namespace sift::coupling::lammps
