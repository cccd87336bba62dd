#pragma once
// Analysis step 3, the PDE route: a nonlinear least-squares fit of the seeded PDE's (q, D) to the
// DEM's phi_l(z, t) history (GSL's trust-region solver, in log parameters so both stay positive,
// bounded to what the history resolves; the Jacobian by central differences with a step of
// sqrt(pde.rtol) in ln q and ln D), with standard errors from the Jacobian's covariance.
#include <limits>
#include <vector>

#include "sift/coupling/case/case.hpp"
#include "sift/progress.hpp"

namespace sift::coupling {

struct PdeFit {
  static constexpr double none = std::numeric_limits<double>::quiet_NaN();
  double q = none, D = none;
  double q_se = none, D_se = none;  // NaN where the Jacobian is rank-deficient, at a bound,
                                    // or after a failed solve
  bool converged = false;           // within 0.1 standard errors of the minimum (edm <= 0.01),
                                    // inside the bounds (false at a bound, after a failed solve,
                                    // when nothing was fitted)
  double edm = none;                // estimated distance to the minimum, squared error units
  bool at_bound = false;            // q or D ended at the edge of what the history resolves
  int pde_solves = 0;               // PDE solves the fit made (its cost)
};

// phi0: the profile at the start on compare_cells cells of [0, h]; target: the profiles at
// `times` (after the start), one row of compare_cells after another. q0: the starting q
// (the starting D gives a Peclet number q0 h / D of 10). q is bounded to [1e-3 h / T, 20 h / t1]
// and D to [1e-6 h^2 / T, 20 h^2 / t1] (t1, T: the first and last of `times`). Returns all NaN
// when there is too little data or the start's solve fails; a failed solve later leaves the
// last accepted position, not converged.
// progress (optional): a phase "pde fit" counting the solves, up to max_pde_fit_solves.
PdeFit fit_pde(const Case& c, double h, const std::vector<double>& phi0,
               const std::vector<double>& times, const std::vector<double>& target, double q0,
               Progress* progress = nullptr);
// The most solves a fit can make: the start's residual and Jacobian (5), then per iteration a
// Jacobian (4) and GSL's trust region's trial steps (at most 16).
int max_pde_fit_solves();

}  // namespace sift::coupling
