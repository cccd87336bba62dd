#pragma once
// `sift cg`'s work: coarse-grain frames again and fit them, into a run file with /cg and /fit.
//   coarse_grain_stored: the frames a `sift run` stored, with the run's case and other [cg] keys
//                        (the same accumulator as in the run, so the same samples give the
//                        same numbers);
//   coarse_grain_foreign: another code's run (MercuryDPM, LAMMPS, LIGGGHTS), read by
//                        coupling/interop into the same frames (docs/interop.md).
#include <string>
#include <vector>

#include "sift/coupling/workflows/output_options.hpp"

namespace sift::coupling {

struct ForeignRun {
  std::string format;                 // mercurydpm | lammps | liggghts
  std::vector<std::string> inputs;    // MercuryDPM: NAME; LAMMPS/LIGGGHTS: dump custom files
  std::vector<std::string> contacts;  // LAMMPS/LIGGGHTS: dump local files
  std::string config;                 // TOML: [interop] + case keys ("" = defaults only)
  std::vector<std::string> sets;      // --set interop.* / cg.* / dem.* overrides
};

struct CgResult {
  std::string output;    // the run file written
  std::string source;    // "stored" or the foreign format's name
  long frames = 0;       // frames read
  long used = 0;         // frames sampled into a window
  std::size_t windows = 0;
};

CgResult coarse_grain_stored(const std::string& run_file, const std::vector<std::string>& sets,
                          const OutputOptions& o);
CgResult coarse_grain_foreign(const ForeignRun& run, const OutputOptions& o);

}  // namespace sift::coupling
