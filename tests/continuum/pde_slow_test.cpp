// Heavy sweeps of the continuum solver: fine grids, long times, extreme mean fractions.
#include <catch2/catch.hpp>

#include "continuum/pde_test_helpers.hpp"

using namespace sift::continuum;
using namespace sift::continuum::testing;

TEST_CASE("Ten segregation times on 1e4 cells: bounded, conservative, steady state reached and kept", "[continuum][slow]") {
  for (double Pe : {1e-2, 1.0, 1e2, 1e4}) {
    for (InitialKind kind : {InitialKind::uniform, InitialKind::inverse}) {
      for (double phi_l : {0.01, 0.5, 0.99}) {
        // 1e4 cells where the fronts are steep; the near-uniform low-Pe cases need fewer.
        PdeParams p = make_case(1.0, 1.0 / Pe, phi_l, kind, Pe >= 100.0 ? 10000 : 2000, 10.0);
        p.output_times = {0.1, 1.0, 3.0, 6.0, 8.0, 10.0};
        p.rtol = 1e-6;
        p.atol = 1e-12;
        INFO("Pe = " << Pe << " phi_l = " << phi_l << " kind " << static_cast<int>(kind));
        const auto s = solve(p);
        check_mass_and_bounds(s);
        if (Pe < 1.0) continue;  // diffusion time h^2/D = 100 h/q: not steady by t = 10
        // Steady state C reached and kept: the last three outputs all match it.
        const ExactSolution c(ExactModel::steady_diffusive, p.q, p.D, p.h, phi_l);
        const auto exact = c.cell_averages(Grid(p.h, p.cells), 10.0);
        // (the bound is the spatial error: cell Peclet 1 at Pe = 1e4).
        for (int k = s.nt() - 3; k < s.nt(); ++k) CHECK(error_norms(s.row(k), exact).l1 < 1e-5);
        CHECK(error_norms(s.row(s.nt() - 3), s.row(s.nt() - 1)).l1 < 0.1 * p.rtol);
      }
    }
  }
}

TEST_CASE("Hyperbolic shocks on 1e4 cells and to ten segregation times stay bounded", "[continuum][slow]") {
  for (double phi_l : {0.01, 0.5, 0.99}) {
    PdeParams p = make_case(1.0, 0.0, phi_l, InitialKind::inverse, 10000, 0.25);
    p.output_times = {0.1, 0.25};
    check_mass_and_bounds(solve(p));
    for (InitialKind kind : {InitialKind::uniform, InitialKind::inverse}) {
      PdeParams q = make_case(1.0, 0.0, phi_l, kind, 1000, 10.0);
      q.output_times = {0.5, 1.0, 2.0, 5.0, 10.0};
      const auto s = solve(q);
      check_mass_and_bounds(s);
      // Fully segregated and held: the exact cell averages of the segregated state.
      CHECK(final_l1(q) < 1e-12);
    }
  }
}

TEST_CASE("Convergence orders hold over longer refinement ladders", "[continuum][slow]") {
  // Where the shocks fall relative to the cells makes single-step orders of B scatter; the
  // least-squares slope over the ladder is the robust measure.
  PdeParams b = make_case(1.0, 0.0, 0.3, InitialKind::inverse, 0, 1.2);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int k = 0; k < 5; ++k) {
    b.cells = 100 << k;
    const double x = std::log2(b.cells), y = std::log2(final_l1(b));
    sx += x; sy += y; sxx += x * x; sxy += x * y;
  }
  CHECK(-(5 * sxy - sx * sy) / (5 * sxx - sx * sx) >= 0.9);
  PdeParams d = make_case(1.0, 0.01, 0.5, InitialKind::uniform, 0, 0.5);
  d.integrator = Integrator::cvode;
  for (double o : observed_orders(d, 400, 4)) CHECK(o >= 1.8);
}
