#include "sift/continuum/solve.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "sift/continuum/initial_condition.hpp"
#include "sift/continuum/integrators/time_integrators.hpp"
#include "sift/continuum/schemes/segregation_rhs.hpp"

namespace sift::continuum {

std::vector<double> resolved_output_times(const PdeParams& params) {
  if (!(params.t_end > 0.0) || !std::isfinite(params.t_end))
    throw std::invalid_argument("pde.t_end must be > 0");
  std::vector<double> times = params.output_times;
  if (times.empty())
    for (int k = 1; k <= 10; ++k) times.push_back(params.t_end * k / 10.0);
  for (std::size_t k = 0; k < times.size(); ++k) {
    // A time past t_end by round-off only (a case's units converted, which the case reader
    // allows to 1e-9) is t_end: refusing it made `sift pde` fail a case `sift check` accepted.
    if (times[k] > params.t_end && times[k] <= params.t_end * (1 + output_time_tolerance))
      times[k] = params.t_end;
    if (!(times[k] > 0.0 && times[k] <= params.t_end))
      throw std::invalid_argument("pde.output_times must lie in (0, t_end]");
    if (k > 0 && !(times[k] > times[k - 1]))
      throw std::invalid_argument("pde.output_times must be strictly ascending");
  }
  return times;
}

Integrator resolved_integrator(const PdeParams& params) {
  const SegregationRhs rhs(params);
  // Central fluxes have no dissipation of their own: without diffusion they oscillate without
  // bound (the solution leaves [0, 1], then turns NaN).
  if (params.scheme == Scheme::central && !rhs.has_diffusion())
    throw std::invalid_argument("pde: the central scheme needs diffusion (D > 0)");
  if (params.scheme == Scheme::central4) {
    // Unlimited fourth-order fluxes: for resolved diffusive solutions, with the implicit BDF.
    if (!rhs.has_diffusion())
      throw std::invalid_argument("pde: the central4 scheme needs diffusion (D > 0)");
    if (params.integrator != Integrator::automatic && params.integrator != Integrator::cvode)
      throw std::invalid_argument("pde: the central4 scheme runs with the cvode integrator only");
    return Integrator::cvode;
  }
  switch (params.integrator) {
    case Integrator::cvode: return Integrator::cvode;
    case Integrator::erk: return Integrator::erk;
    case Integrator::arkode: return rhs.has_diffusion() ? Integrator::arkode : Integrator::erk;
    case Integrator::automatic:
      if (!rhs.has_diffusion()) return Integrator::erk;
      return rhs.cell_peclet() <= params.peclet_switch ? Integrator::cvode : Integrator::arkode;
  }
  return Integrator::cvode;
}

std::string integrator_name(Integrator integrator) {
  switch (integrator) {
    case Integrator::cvode: return "cvode-bdf";
    case Integrator::arkode: return "arkode-imex";
    case Integrator::erk: return "arkode-erk-ssprk3";
    case Integrator::automatic: return "automatic";
  }
  return "?";
}

std::string scheme_name(const PdeParams& params) {
  switch (params.scheme) {
    case Scheme::godunov_first_order: return "godunov-first-order";
    case Scheme::godunov_weno3: return "godunov-weno3";
    case Scheme::central: return "central";
    case Scheme::central4: return "central4";
    case Scheme::godunov_muscl:
      switch (params.limiter) {
        case Limiter::minmod: return "godunov-muscl-minmod";
        case Limiter::van_leer: return "godunov-muscl-vanleer";
        case Limiter::mc: return "godunov-muscl-mc";
      }
  }
  return "?";
}

PdeSolution solve(const PdeParams& params, const std::function<void(double t)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (!(params.rtol > 0.0) || !(params.atol > 0.0))
    throw std::invalid_argument("pde.rtol and pde.atol must be > 0");
  const SegregationRhs rhs(params);
  const std::vector<double> times = resolved_output_times(params);
  const std::vector<double> phi0 = initial_cell_averages(params.initial, rhs.grid());
  const Integrator integrator = resolved_integrator(params);

  PdeSolution out;
  out.z = rhs.grid().centres();
  out.integrator = integrator_name(integrator);
  out.scheme = scheme_name(params);
  out.t.reserve(times.size() + 1);
  out.phi.reserve((times.size() + 1) * phi0.size());
  out.t.push_back(0.0);
  out.phi.insert(out.phi.end(), phi0.begin(), phi0.end());
  const OutputFn record = [&](double t, std::span<const double> phi) {
    out.t.push_back(t);
    out.phi.insert(out.phi.end(), phi.begin(), phi.end());
    if (progress) progress(t);
  };

  IntegrationStats stats;
  switch (integrator) {
    case Integrator::cvode:
      stats = integrate_cvode(rhs, params.rtol, params.atol, phi0, times, record);
      break;
    case Integrator::arkode:
      stats = integrate_arkode_imex(rhs, params.rtol, params.atol, phi0, times, record);
      break;
    case Integrator::erk: stats = integrate_erk_ssp(rhs, params.cfl, phi0, times, record); break;
    case Integrator::automatic: break;  // resolved above
  }
  out.rhs_evaluations = stats.rhs_evaluations;
  out.steps = stats.steps;
  out.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

PdeErrors errors_against(const PdeSolution& solution, const ExactSolution& exact, double h) {
  const Grid grid(h, solution.nz());
  PdeErrors e;
  const auto initial = solution.row(0);
  for (int k = 0; k < solution.nt(); ++k) {
    const auto ex = exact.cell_averages(grid, solution.t[k]);
    e.exact_phi.insert(e.exact_phi.end(), ex.begin(), ex.end());
    const auto norms = error_norms(solution.row(k), ex);
    e.l1.push_back(norms.l1);
    e.linf.push_back(norms.linf);
    e.mass.push_back(mass_error(solution.row(k), initial));
  }
  return e;
}

}  // namespace sift::continuum
