#pragma once
// The top-level entry of the continuum layer: solve the case's PDE and, where an exact solution
// exists, measure the error. Used by `sift pde`, `sift run` and the benchmarks.
#include <functional>
#include <span>
#include <optional>
#include <string>
#include <vector>

#include "sift/continuum/error_norms.hpp"
#include "sift/continuum/exact/exact_solution.hpp"
#include "sift/continuum/pde_params.hpp"

namespace sift::continuum {

struct PdeSolution {
  std::vector<double> t;    // nt output times: 0 first, then output_times (or 10 equal steps)
  std::vector<double> z;    // nz cell centres
  std::vector<double> phi;  // nt x nz, row-major: cell averages of phi^l
  double wall_seconds = 0.0;
  long rhs_evaluations = 0;
  long steps = 0;
  std::string integrator;  // "cvode-bdf", "arkode-imex", "arkode-erk-ssprk3"
  std::string scheme;      // "godunov-muscl-mc", "godunov-weno3", "godunov-first-order", ...

  int nt() const { return static_cast<int>(t.size()); }
  int nz() const { return static_cast<int>(z.size()); }
  std::span<const double> row(int k) const { return {phi.data() + k * z.size(), z.size()}; }
};

// Throws std::invalid_argument for inconsistent parameters (non-ascending output times, times
// outside (0, t_end], rtol/atol <= 0, ...) and sift::SolverError when SUNDIALS fails.
// progress(t) is called after each output time.
PdeSolution solve(const PdeParams& params, const std::function<void(double t)>& progress = {});

// The integrator `automatic` resolves to (never automatic), and the output times solve() uses.
Integrator resolved_integrator(const PdeParams& params);
// The relative round-off by which an output time may pass t_end and still count as t_end.
inline constexpr double output_time_tolerance = 1e-9;
std::vector<double> resolved_output_times(const PdeParams& params);
std::string scheme_name(const PdeParams& params);
std::string integrator_name(Integrator integrator);

// Errors at every output time against an exact solution (nt entries each); the exact cell
// averages are returned too, nt x nz row-major, for /pde/exact/phi.
struct PdeErrors {
  std::vector<double> exact_phi;
  std::vector<double> l1, linf, mass;
};
PdeErrors errors_against(const PdeSolution& solution, const ExactSolution& exact, double h);

}  // namespace sift::continuum
