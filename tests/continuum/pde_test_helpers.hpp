#pragma once
// Shared helpers of the continuum tests: run a case, compare with its exact solution, measure
// observed orders and check mass and bounds at every output.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sift/continuum/solve.hpp"

namespace sift::continuum::testing {

inline PdeParams make_case(double q, double D, double phi_large, InitialKind kind, int cells,
                           double t_end) {
  PdeParams p;
  p.q = q;
  p.D = D;
  p.h = 1.0;
  p.cells = cells;
  p.t_end = t_end;
  p.output_times = {t_end};
  p.initial.kind = kind;
  p.initial.phi_large = phi_large;
  p.rtol = 1e-8;
  p.atol = 1e-11;
  return p;
}

// L1 error at the final output against the case's exact solution.
inline double final_l1(const PdeParams& p) {
  const auto exact = exact_solution_for(p);
  REQUIRE(exact.has_value());
  const auto s = solve(p);
  const Grid grid(p.h, p.cells);
  return error_norms(s.row(s.nt() - 1), exact->cell_averages(grid, s.t.back())).l1;
}

// Observed orders log2(e_k / e_{k+1}) over grids n0, 2 n0, 4 n0, ...
inline std::vector<double> observed_orders(PdeParams p, int n0, int levels) {
  std::vector<double> errors, orders;
  for (int k = 0; k < levels; ++k) {
    p.cells = n0 << k;
    errors.push_back(final_l1(p));
  }
  for (int k = 0; k + 1 < levels; ++k) orders.push_back(std::log2(errors[k] / errors[k + 1]));
  INFO("errors " << errors.front() << " ... " << errors.back());
  return orders;
}

// Mass conserved to mass_tol (relative) and 0 <= phi <= 1 within bound_tol at every output.
inline void check_mass_and_bounds(const PdeSolution& s, double mass_tol = 1e-12,
                                  double bound_tol = 1e-10) {
  const auto initial = s.row(0);
  for (int k = 0; k < s.nt(); ++k) {
    const auto row = s.row(k);
    INFO("t = " << s.t[k] << " integrator " << s.integrator << " scheme " << s.scheme);
    CHECK(mass_error(row, initial) <= mass_tol);
    const auto [lo, hi] = std::minmax_element(row.begin(), row.end());
    CHECK(*lo >= -bound_tol);
    CHECK(*hi <= 1.0 + bound_tol);
  }
}

}  // namespace sift::continuum::testing
