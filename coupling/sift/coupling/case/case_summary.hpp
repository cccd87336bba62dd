#pragma once
// What a resolved case implies, for `sift check` and `sift sweep --dry-run`: scale factors, time
// steps, step count, stiffness, and the DEM's work and wall time on this machine class.
#include <string>

#include "sift/coupling/case/case.hpp"

namespace sift::coupling {

// The derived quantities `sift check` prints above the resolved case.
std::string case_summary(const Case& c);

// The DEM's work and wall time on this machine class: steps and neighbour-list builds counted,
// at measured costs (docs/performance.md, "What sift check estimates").
struct DemWork {
  double steps = 0, builds = 0, seconds = 0;
};
DemWork estimated_dem_work(const Case& c);

}  // namespace sift::coupling
