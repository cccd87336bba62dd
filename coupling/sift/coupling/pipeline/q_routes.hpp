#pragma once
// Analysis step 3: the segregation velocity scale q by the routes that need no PDE.
//  - eq. 9, q = B g cos(theta) / c, and w_l - w = q <phi_s>_l, both from B, c and the relative
//    velocity pooled over a set of windows (ratios of sums, DESIGN §4), with jackknife errors
//    over those windows;
//  - the initial rise of the large particles' centre of mass, dz_l/dt = q phi_s0 (a straight
//    line fitted by least squares).
#include <limits>
#include <vector>

#include "sift/fit/segregation_fit.hpp"

namespace sift::coupling {

struct PooledQ {
  static constexpr double none = std::numeric_limits<double>::quiet_NaN();
  double B = none, c = none, q_eq9 = none, q_wrel = none;
  double q_eq9_se = none, q_wrel_se = none;  // jackknife over the windows (needs 3 or more)
};

// Windows pooled: B = sum B_num / sum B_den, c = sum c_num / sum c_den, q_wrel = sum w_rel /
// sum <phi_s>_l. Empty input: all NaN.
PooledQ pooled_q(const std::vector<const fit::SegregationFit*>& windows, double g_normal);

struct LineFit {
  static constexpr double none = std::numeric_limits<double>::quiet_NaN();
  double slope = none, slope_se = none;  // se needs 3 points or more
};

// Ordinary least squares z = a + slope t (GSL's gsl_fit_linear).
LineFit fit_line(const std::vector<double>& t, const std::vector<double>& z);

}  // namespace sift::coupling
