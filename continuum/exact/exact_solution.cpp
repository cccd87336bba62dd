#include "sift/continuum/exact/exact_solution.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "sift/continuum/exact/cole_hopf.hpp"
#include "sift/continuum/exact/hyperbolic.hpp"
#include "sift/continuum/exact/steady_diffusive.hpp"

namespace sift::continuum {

ExactSolution::ExactSolution(ExactModel model, double q, double D, double h, double phi_large_mean)
    : model_(model), q_(q), D_(D), h_(h), phi_large_(phi_large_mean) {
  if (!(q > 0.0) || !(h > 0.0) || !(D >= 0.0))
    throw std::invalid_argument("exact solution: needs q > 0, h > 0, D >= 0");
  if (!(phi_large_mean >= 0.0 && phi_large_mean <= 1.0))
    throw std::invalid_argument("exact solution: mean large fraction must lie in [0, 1]");
  const bool diffusive = model == ExactModel::steady_diffusive || model == ExactModel::cole_hopf;
  if (diffusive && !(D > 0.0)) throw std::invalid_argument("exact solutions C and D need D > 0");
  if (!diffusive && D != 0.0) throw std::invalid_argument("exact solutions A and B need D = 0");
  Pe_ = diffusive ? q * h / D : std::numeric_limits<double>::infinity();
}

std::string_view ExactSolution::name() const {
  switch (model_) {
    case ExactModel::homogeneous_hyperbolic: return "A";
    case ExactModel::inverse_hyperbolic: return "B";
    case ExactModel::steady_diffusive: return "C";
    case ExactModel::cole_hopf: return "D";
    case ExactModel::segregated_hyperbolic: return "segregated";
  }
  return "?";
}

std::string_view ExactSolution::description() const {
  switch (model_) {
    case ExactModel::homogeneous_hyperbolic: return "A: homogeneous start, D = 0 (Gray & Thornton 2005)";
    case ExactModel::inverse_hyperbolic: return "B: inversely graded start, D = 0 (Gray & Thornton 2005)";
    case ExactModel::steady_diffusive: return "C: steady state with diffusion (Gray & Chugunov 2006)";
    case ExactModel::cole_hopf: return "D: homogeneous start with diffusion, Cole-Hopf series";
    case ExactModel::segregated_hyperbolic: return "segregated start, D = 0: stationary";
  }
  return "?";
}

double ExactSolution::average_large(double z0, double z1, double t) const {
  const double a = z0 / h_, b = z1 / h_, s = scaled_time(t), phi0_small = 1.0 - phi_large_;
  switch (model_) {
    case ExactModel::homogeneous_hyperbolic:
      return 1.0 - exact::homogeneous_small(phi0_small, s).average(a, b);
    case ExactModel::inverse_hyperbolic:
      return 1.0 - exact::inverse_small(phi0_small, s).average(a, b);
    case ExactModel::segregated_hyperbolic:
      return 1.0 - exact::segregated_small(phi0_small).average(a, b);
    case ExactModel::steady_diffusive:
      return exact::SteadyDiffusive(Pe_, phi0_small).average_large(a, b);
    case ExactModel::cole_hopf: return exact::ColeHopf(Pe_, phi0_small).average_large(a, b, s);
  }
  return 0.0;
}

double ExactSolution::phi_large(double z, double t) const {
  const double x = z / h_, s = scaled_time(t), phi0_small = 1.0 - phi_large_;
  switch (model_) {
    case ExactModel::homogeneous_hyperbolic:
      return 1.0 - exact::homogeneous_small(phi0_small, s).value(x);
    case ExactModel::inverse_hyperbolic: return 1.0 - exact::inverse_small(phi0_small, s).value(x);
    case ExactModel::segregated_hyperbolic:
      return 1.0 - exact::segregated_small(phi0_small).value(x);
    case ExactModel::steady_diffusive: return exact::SteadyDiffusive(Pe_, phi0_small).phi_large(x);
    case ExactModel::cole_hopf: return exact::ColeHopf(Pe_, phi0_small).phi_large(x, s);
  }
  return 0.0;
}

std::vector<double> ExactSolution::cell_averages(const Grid& grid, double t) const {
  // Build each model once per call, not once per cell.
  const double s = scaled_time(t), phi0_small = 1.0 - phi_large_;
  std::vector<double> out(grid.cells);
  auto from_pieces = [&](const exact::PiecewiseLinear& small) {
    const auto large = small.complement();
    for (int i = 0; i < grid.cells; ++i)
      out[i] = large.average(grid.face(i) / h_, grid.face(i + 1) / h_);
  };
  switch (model_) {
    case ExactModel::homogeneous_hyperbolic: from_pieces(exact::homogeneous_small(phi0_small, s)); break;
    case ExactModel::inverse_hyperbolic: from_pieces(exact::inverse_small(phi0_small, s)); break;
    case ExactModel::segregated_hyperbolic: from_pieces(exact::segregated_small(phi0_small)); break;
    case ExactModel::steady_diffusive: {
      const exact::SteadyDiffusive c(Pe_, phi0_small);
      for (int i = 0; i < grid.cells; ++i)
        out[i] = c.average_large(grid.face(i) / h_, grid.face(i + 1) / h_);
      break;
    }
    case ExactModel::cole_hopf: out = exact::ColeHopf(Pe_, phi0_small).cell_averages_large(grid.cells, s); break;
  }
  return out;
}

std::optional<ExactSolution> exact_solution_for(const PdeParams& params) {
  if (!params.q_profile.empty() || !params.D_profile.empty()) return std::nullopt;
  if (!(params.q > 0.0) || !(params.h > 0.0) || !(params.D >= 0.0)) return std::nullopt;
  const auto& init = params.initial;
  const bool hyperbolic = params.D == 0.0;
  auto make = [&](ExactModel m, double phi_large) { return ExactSolution(m, params.q, params.D, params.h, phi_large); };
  if (init.kind == InitialKind::uniform) {
    if (hyperbolic) return make(ExactModel::homogeneous_hyperbolic, init.phi_large);
    // The Fourier series for psi cancels to a relative e^{-|a|}, a = Pe (phi_l - 1/2), near a
    // wall at early times: beyond |a| = 20 it cannot give 1e-8, so no exact solution is claimed.
    const double Pe = params.q * params.h / params.D;
    if (std::abs(Pe * (init.phi_large - 0.5)) > 20.0) return std::nullopt;
    // The series needs about sqrt(40 Pe / (pi^2 t)) modes: beyond Pe = 1e12 no output time a
    // run would ask for is reached with max_modes (and at Pe = 1e200 its coefficients, ~Pe^2,
    // overflowed: sift pde printed NaN errors with exit 0). Before first_accurate_time the
    // values are a truncated series, marked as before the solution applies.
    if (!(Pe <= 1e12)) return std::nullopt;
    ExactSolution d = make(ExactModel::cole_hopf, init.phi_large);
    d.valid_from_ = exact::ColeHopf::first_accurate_time(Pe) * params.h / params.q;
    return d;
  }
  if (hyperbolic) {
    if (init.kind == InitialKind::inverse) return make(ExactModel::inverse_hyperbolic, init.phi_large);
    if (init.kind == InitialKind::normal) return make(ExactModel::segregated_hyperbolic, init.phi_large);
    return std::nullopt;
  }
  // Diffusive, non-uniform start: only the steady state C is known; its mean is that of the data.
  double mean = init.phi_large;
  if (init.kind == InitialKind::profile) {
    return std::nullopt;  // the mean of a profile is known only once it is averaged on a grid
  }
  ExactSolution c = make(ExactModel::steady_diffusive, mean);
  // Slowest decay rate of the linearised problem, lambda_1 = pi^2/Pe + Pe/4 (scaled time).
  const double Pe = c.peclet();
  // The transient of psi decays like e^{-lambda_1 t} against a steady psi_s as small as
  // e^{-(k - a)/2 - max(a, 0)} (k = Pe/2, a = Pe (1/2 - phi0_s)), starting from at most
  // e^{Pe/2}: e^-36 of relative weight is reached after (36 + Pe/2 + (k - a)/2 + max(a, 0))/lambda_1.
  const double lambda_1 = std::numbers::pi * std::numbers::pi / Pe + 0.25 * Pe;
  const double k = 0.5 * Pe, a = Pe * (mean - 0.5);
  c.valid_from_ = (36.0 + 0.5 * Pe + 0.5 * (k - a) + std::max(a, 0.0)) / lambda_1 * params.h / params.q;
  return c;
}

}  // namespace sift::continuum
