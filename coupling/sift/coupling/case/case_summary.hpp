#pragma once
// What a resolved case implies, for `sift check` and `sift sweep --dry-run`: scale factors, time
// steps, step count, stiffness, and the DEM's work and wall time on the measured host class.
#include <string>

#include "sift/coupling/case/case.hpp"

namespace sift::coupling {

// The CPU class the estimate is for: the costs were measured on two 2-core hosts, one with
// AVX-512 (Zen 5) and one without (Zen 3, AVX2), where the DEM's SIMD loops run at half the
// width. The summary stays a function of its arguments: the caller asks the CPU (this_host()).
struct EstimateHost {
  bool avx512 = true;
};
EstimateHost this_host();

// The derived quantities `sift check` prints above the resolved case.
std::string case_summary(const Case& c, EstimateHost host = {});

// The DEM's work and wall time on the host class: steps and neighbour-list builds counted, at
// the costs measured there (docs/performance.md, "What sift check estimates, recalibrated on nine
// runs", "sift check on this engine; the paper cases' runs" (Zen 3) and "The AVX-512 host
// again" (Zen 5)).
struct DemWork {
  double steps = 0, builds = 0, seconds = 0;
  double steps_seconds = 0, builds_seconds = 0;  // the two parts of seconds
};
DemWork estimated_dem_work(const Case& c, EstimateHost host = {});

// Profile nodes the coarse-graining spans: the packing's height at its loosest (dem.fill_fraction)
// plus the base, a large particle and six kernel widths, over cg.dz.
double estimated_profile_nodes(const Case& c);

// The coarse-graining's work: at most t_end / cg.sample_interval samples (every transient and
// steady window together cover the run at most once), each of the scene's particles and about
// contacts_per_particle contacts each on estimated_profile_nodes(), by the route the sampler
// would take (cg/sample_cost.hpp).
struct CgWork {
  double samples = 0, nodes = 0, items = 0;
  bool binned = false;
  double terms = 0, seconds = 0;  // all samples
};
CgWork estimated_cg_work(const Case& c);

}  // namespace sift::coupling
