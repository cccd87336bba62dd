#pragma once
// `sift crosscheck`'s work: the case on sift's engine and on LAMMPS, `seeds` realisations each
// (runs reused when complete and made from the same case), then the statistics compared
// (coupling/crosscheck/comparison.hpp) into DIR/summary.md and plots.
#include <string>
#include <vector>

namespace sift::coupling {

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
};

struct CrosscheckResult {
  std::string report;  // Markdown, as in DIR/summary.md
  bool agree = false;  // every compared statistic within the combined uncertainty
};

CrosscheckResult run_crosscheck(const CrosscheckOptions& o);

}  // namespace sift::coupling
