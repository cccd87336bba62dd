#pragma once
// Exact solutions A-D of reference/segregation-exact.md in DIMENSIONAL form and for the LARGE
// fraction phi^l = 1 - phi^s, as the solver computes it: z in [0, h], t in the case's units,
// z_scaled = z / h, t_scaled = t q / h, Pe = q h / D, mean small fraction 1 - phi_large.
#include <optional>
#include <string_view>
#include <vector>

#include "sift/continuum/grid.hpp"
#include "sift/continuum/pde_params.hpp"

namespace sift::continuum {

enum class ExactModel {
  homogeneous_hyperbolic,  // A: uniform start, D = 0
  inverse_hyperbolic,      // B: small on top of large, D = 0
  steady_diffusive,        // C: the t -> infinity state with D > 0 (any start of that mean)
  cole_hopf,               // D: uniform start, D > 0
  segregated_hyperbolic,   // large on top of small, D = 0: already steady
};

class ExactSolution {
 public:
  // q > 0, h > 0, D >= 0 (> 0 for C and D), phi_large_mean in [0, 1]; else
  // std::invalid_argument.
  ExactSolution(ExactModel model, double q, double D, double h, double phi_large_mean);

  ExactModel model() const { return model_; }
  std::string_view name() const;         // "A", "B", "C", "D", "segregated"
  std::string_view description() const;  // one line, for logs and the HDF5 model attribute
  // Earliest time from which the formula is the solution (to round-off): 0 for A, B and the
  // segregated state; for C used as the solution of a non-uniform diffusive start, where the
  // slowest mode has decayed by e^-36; for D, where its series' modes reach that accuracy
  // (ColeHopf::first_accurate_time: 1e-9 of h/q at Pe = 10, 1e-2 at Pe = 1e8).
  double valid_from() const { return valid_from_; }
  // Whether the formula is the solution at t: from valid_from(), and for D also at t = 0 (its
  // uniform start).
  bool applies_at(double t) const {
    return t >= valid_from_ || (t == 0.0 && model_ == ExactModel::cole_hopf);
  }

  double phi_large(double z, double t) const;
  double average_large(double z0, double z1, double t) const;
  std::vector<double> cell_averages(const Grid& grid, double t) const;

  double peclet() const { return Pe_; }
  double scaled_time(double t) const { return t * q_ / h_; }

 private:
  friend std::optional<ExactSolution> exact_solution_for(const PdeParams& params);
  ExactModel model_;
  double q_, D_, h_, phi_large_, Pe_;
  double valid_from_ = 0.0;
};

// The exact solution of a case, if it has one: constant q > 0 and D (no profiles), and
//   uniform start:  A if D = 0, D if 0 < Pe = q h / D <= 1e12 (none beyond: see
//                   valid_from());
//   inverse start:  B if D = 0, C (valid_from() > 0) if D > 0;
//   normal start:   the segregated steady state if D = 0, C (valid_from() > 0) if D > 0;
//   profile start:  C (valid_from() > 0) if D > 0, none if D = 0.
std::optional<ExactSolution> exact_solution_for(const PdeParams& params);

}  // namespace sift::continuum
