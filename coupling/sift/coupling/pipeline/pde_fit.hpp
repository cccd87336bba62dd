#pragma once
// Analysis step 3, the PDE route: a nonlinear least-squares fit of the seeded PDE's (q, D) to the
// DEM's phi_l(z, t) history (GSL's trust-region solver, in log parameters so both stay positive;
// the Jacobian by central differences with a step of sqrt(pde.rtol) in ln q and ln D), with
// standard errors from the Jacobian's covariance.
#include <limits>
#include <vector>

#include "sift/coupling/case/case.hpp"

namespace sift::coupling {

struct PdeFit {
  static constexpr double none = std::numeric_limits<double>::quiet_NaN();
  double q = none, D = none;
  double q_se = none, D_se = none;  // NaN where the Jacobian is rank-deficient
  bool converged = false;           // GSL reached its tolerances (false at its iteration limit,
                                    // and when nothing was fitted)
};

// phi0: the profile at the start on compare_cells cells of [0, h]; target: the profiles at
// `times` (after the start), one row of compare_cells after another. q0: the starting q
// (the starting D gives a Peclet number q0 h / D of 10). Returns all NaN
// when there is too little data or GSL fails.
PdeFit fit_pde(const Case& c, double h, const std::vector<double>& phi0,
               const std::vector<double>& times, const std::vector<double>& target, double q0);

}  // namespace sift::coupling
