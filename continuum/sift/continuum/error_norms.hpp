#pragma once
// Errors of a numerical solution against exact cell averages on the same uniform grid:
//   l1   = sum_i |phi_i - phi_exact_i| dz / h   (the mean absolute error over the depth)
//   linf = max_i |phi_i - phi_exact_i|
//   mass = |sum_i phi_i - sum_i phi0_i| / sum_i phi0_i, relative to the initial large mass
//          (absolute when that is zero).
#include <span>

namespace sift::continuum {

struct ErrorNorms {
  double l1 = 0.0, linf = 0.0;
};

ErrorNorms error_norms(std::span<const double> phi, std::span<const double> phi_exact);
double mass_error(std::span<const double> phi, std::span<const double> phi_initial);

}  // namespace sift::continuum
