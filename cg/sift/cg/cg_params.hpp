#pragma once
// Coarse-graining parameters (DESIGN §3, §6 [cg]), in the run's scaled units.
#include <limits>
#include <string>

namespace sift::cg {

enum class KernelKind { lucy, gauss, heaviside };
enum class StressSplit { branch, equal };

struct TimeWindows {
  double start = 0.0;   // first transient window starts here
  double stop = 0.0;    // last transient window starts at or before this (stop < start: none)
  double length = 1.0;  // each window is [t, t + length]
};

struct CgParams {
  KernelKind kernel = KernelKind::lucy;
  double width = 1.0;        // w; Lucy cutoff c = 2w, Gauss cutoff 3w
  StressSplit split = StressSplit::branch;
  double dz = 0.1;           // profile spacing
  double sample_interval = 0.01;
  double steady_t0 = 5.0;    // steady window [t0, t1]
  double steady_t1 = 10.0;
  TimeWindows windows{0.0, 9.0, 1.0};
  // Profile range; both NaN (or z_min >= z_max): from the first sampled frame, min z - cutoff to
  // max z + cutoff over all particles (docs/coarse-graining.md).
  double z_min = std::numeric_limits<double>::quiet_NaN();
  double z_max = std::numeric_limits<double>::quiet_NaN();
  int blocks = 10;           // blocks per window for the standard errors (block averaging)
  int threads = 1;           // OpenMP threads per sample; 0 = all available (one per 2000 items)
};

}  // namespace sift::cg
