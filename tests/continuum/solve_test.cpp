#include <catch2/catch.hpp>

#include <cmath>

#include "continuum/pde_test_helpers.hpp"
#include "sift/error.hpp"

using namespace sift::continuum;
using namespace sift::continuum::testing;

TEST_CASE("A converges at first order before and after the shocks meet", "[continuum][convergence]") {
  // Just after the shocks meet (t = 1) the smeared fronts are still merging; soon after, the
  // scheme holds the stationary shock exactly (Godunov's F(0, 1) = 0): error at round-off.
  for (double phi_l : {0.5, 0.3}) {
    for (double t : {0.5, 1.02}) {
      const auto orders = observed_orders(make_case(1.0, 0.0, phi_l, InitialKind::uniform, 0, t), 100, 3);
      INFO("t = " << t << " phi_l = " << phi_l);
      for (double o : orders) CHECK(o >= 0.9);
    }
  }
  for (double phi_l : {0.5, 0.25, 1.0 / 3.0})
    CHECK(final_l1(make_case(1.0, 0.0, phi_l, InitialKind::uniform, 200, 1.5)) < 1e-13);
  // Off-centre mean and dimensional units: q = 3, h = 2 (scaled t = 0.6).
  PdeParams p = make_case(3.0, 0.0, 0.2, InitialKind::uniform, 0, 0.4);
  p.h = 2.0;
  for (double o : observed_orders(p, 100, 3)) CHECK(o >= 0.9);
}

TEST_CASE("B converges at first order in the fan and after the curved shocks form", "[continuum][convergence]") {
  // phi_l = 0.3: the fan reaches the surface at t = 0.3 and the base at 0.7; t_seg = 1.92.
  for (double t : {0.2, 1.2}) {
    const auto orders = observed_orders(make_case(1.0, 0.0, 0.3, InitialKind::inverse, 0, t), 100, 3);
    INFO("t = " << t);
    for (double o : orders) CHECK(o >= 0.9);
  }
}

TEST_CASE("C: the steady state converges at second order (Pe = 10, 100)", "[continuum][convergence]") {
  for (double Pe : {10.0, 100.0}) {
    PdeParams p = make_case(1.0, 1.0 / Pe, 0.4, InitialKind::inverse, 0, 1.0);
    p.t_end = exact_solution_for(p)->valid_from();
    p.output_times = {p.t_end};
    p.integrator = Integrator::cvode;
    INFO("Pe = " << Pe);
    for (double o : observed_orders(p, Pe < 50 ? 50 : 400, 3)) CHECK(o >= 1.8);
  }
}

TEST_CASE("D: the transient with diffusion converges at second order (Pe = 10, 100)", "[continuum][convergence]") {
  for (double Pe : {10.0, 100.0}) {
    PdeParams p = make_case(1.0, 1.0 / Pe, 0.3, InitialKind::uniform, 0, 0.3);
    p.integrator = Integrator::cvode;
    INFO("Pe = " << Pe);
    for (double o : observed_orders(p, Pe < 50 ? 50 : 200, 3)) CHECK(o >= 1.8);
  }
}

TEST_CASE("central4 converges at fourth order on the steady state and the transient (Pe = 10, 100)",
          "[continuum][convergence]") {
  for (double Pe : {10.0, 100.0}) {
    INFO("Pe = " << Pe);
    PdeParams c = make_case(1.0, 1.0 / Pe, 0.4, InitialKind::inverse, 0, 1.0);
    c.t_end = exact_solution_for(c)->valid_from();
    c.output_times = {c.t_end};
    c.scheme = Scheme::central4;
    c.rtol = 1e-10;
    c.atol = 1e-13;
    for (double o : observed_orders(c, Pe < 50 ? 25 : 100, 3)) CHECK(o >= 3.5);
    PdeParams d = make_case(1.0, 1.0 / Pe, 0.3, InitialKind::uniform, 0, 0.3);
    d.scheme = Scheme::central4;
    d.rtol = 1e-10;
    d.atol = 1e-13;
    for (double o : observed_orders(d, Pe < 50 ? 25 : 100, 3)) CHECK(o >= 3.5);
    d.cells = 200;
    check_mass_and_bounds(solve(d), 1e-12, 1e-6);
  }
  PdeParams bad = make_case(1.0, 0.0, 0.3, InitialKind::uniform, 50, 0.3);
  bad.scheme = Scheme::central4;
  CHECK_THROWS_AS(solve(bad), std::invalid_argument);  // no diffusion
  bad.D = 0.01;
  bad.integrator = Integrator::arkode;
  CHECK_THROWS_AS(solve(bad), std::invalid_argument);  // no IMEX split
}

TEST_CASE("Mass and bounds hold at every output on shock cases", "[continuum][bounds]") {
  for (InitialKind kind : {InitialKind::uniform, InitialKind::inverse, InitialKind::normal}) {
    for (double phi_l : {0.01, 0.5, 0.99}) {
      // WENO3 is left out: its two face values of a cell need not average to the cell value,
      // so the convex-combination argument fails and it undershoots by ~1e-7 (continuum.md).
      for (Scheme s : {Scheme::godunov_muscl, Scheme::godunov_first_order}) {
        PdeParams p = make_case(1.0, 0.0, phi_l, kind, 200, 3.0);
        p.output_times = {0.1, 0.5, 1.0, 2.0, 3.0};
        p.scheme = s;
        check_mass_and_bounds(solve(p));
      }
    }
  }
}

TEST_CASE("Mass and bounds hold with diffusion across Peclet numbers and integrators", "[continuum][bounds]") {
  // BDF is not bound-preserving: where the cell Peclet number exceeds peclet_switch (here only
  // Pe = 1e4 on 200 cells, cell Pe = 50) it overshoots by ~0.1 rtol, so automatic picks IMEX.
  for (double Pe : {1e-2, 1.0, 1e2, 1e4}) {
    for (Integrator integ : {Integrator::automatic, Integrator::cvode, Integrator::arkode}) {
      if (integ == Integrator::cvode && Pe / 200 > PdeParams{}.peclet_switch) continue;
      for (double phi_l : {0.01, 0.5, 0.99}) {
        PdeParams p = make_case(1.0, 1.0 / Pe, phi_l, InitialKind::inverse, 200, 2.0);
        p.output_times = {0.05, 0.5, 1.0, 2.0};
        p.integrator = integ;
        p.rtol = 1e-6;
        p.atol = 1e-12;
        INFO("Pe = " << Pe << " phi_l = " << phi_l);
        check_mass_and_bounds(solve(p));
      }
    }
  }
}

TEST_CASE("Step initial profile: mass and bounds", "[continuum][bounds]") {
  PdeParams p = make_case(1.0, 0.0, 0.5, InitialKind::profile, 300, 2.0);
  p.initial.profile = {{0.0, 0.3, 0.3, 0.7, 0.7, 1.0}, {0.2, 0.2, 0.9, 0.9, 0.0, 0.0}};
  p.output_times = {0.25, 1.0, 2.0};
  check_mass_and_bounds(solve(p));
  p.D = 1e-3;
  check_mass_and_bounds(solve(p));
}

TEST_CASE("CVODE and ARKODE agree within the requested tolerance on a diffusive case", "[continuum][integrators]") {
  PdeParams p = make_case(1.0, 0.1, 0.4, InitialKind::uniform, 100, 1.0);
  p.output_times = {0.1, 0.5, 1.0};
  p.rtol = 1e-7;
  p.atol = 1e-10;
  p.integrator = Integrator::cvode;
  const auto cv = solve(p);
  p.integrator = Integrator::arkode;
  const auto ark = solve(p);
  REQUIRE(cv.integrator == "cvode-bdf");
  REQUIRE(ark.integrator == "arkode-imex");
  double diff = 0.0;
  for (std::size_t i = 0; i < cv.phi.size(); ++i) diff = std::max(diff, std::abs(cv.phi[i] - ark.phi[i]));
  CHECK(diff <= 10.0 * p.rtol);
  // Both reach the exact solution up to the spatial error of 100 cells.
  const auto exact = exact_solution_for(p);
  const auto e = errors_against(cv, *exact, p.h);
  CHECK(e.l1.back() < 1e-4);
}

TEST_CASE("A q(z) profile (q = S shear rate, Fan et al. 2014) conserves mass and stays bounded", "[continuum][profile]") {
  // Bagnold shear rate in a chute, gamma_dot ~ sqrt(h - z) (fastest shearing at the base).
  PdeParams p = make_case(1.0, 0.0, 0.4, InitialKind::uniform, 200, 2.0);
  p.output_times = {0.5, 1.0, 2.0};
  for (int k = 0; k <= 20; ++k) {
    const double z = k / 20.0;
    p.q_profile.z.push_back(z);
    p.q_profile.value.push_back(1.5 * std::sqrt(1.0 - z) + 0.05);
  }
  check_mass_and_bounds(solve(p));
  p.D = 0.01;
  p.D_profile = {{0.0, 1.0}, {0.02, 0.005}};
  for (Integrator integ : {Integrator::cvode, Integrator::arkode}) {
    p.integrator = integ;
    check_mass_and_bounds(solve(p));
  }
}

TEST_CASE("solve reports at exactly the requested times and picks integrators", "[continuum][solve]") {
  PdeParams p = make_case(1.0, 0.0, 0.5, InitialKind::uniform, 50, 1.0);
  p.output_times = {0.1, 1.0 / 3.0, 0.7, 1.0};
  const auto s = solve(p);
  REQUIRE(s.nt() == 5);
  CHECK(s.t[0] == 0.0);
  for (int k = 0; k < 4; ++k) CHECK(s.t[k + 1] == p.output_times[k]);
  CHECK(s.nz() == 50);
  CHECK(s.z[0] == Approx(0.01));
  CHECK(s.integrator == "arkode-erk-ssprk3");
  CHECK(s.scheme == "godunov-muscl-mc");
  CHECK(s.rhs_evaluations > 0);
  p.output_times.clear();
  CHECK(solve(p).nt() == 11);
  p.D = 0.1;  // cell Peclet 0.2: BDF
  CHECK(resolved_integrator(p) == Integrator::cvode);
  p.D = 1e-4;  // cell Peclet 200: IMEX
  CHECK(resolved_integrator(p) == Integrator::arkode);
}

TEST_CASE("solve rejects inconsistent parameters", "[continuum][solve]") {
  PdeParams p = make_case(1.0, 0.0, 0.5, InitialKind::uniform, 50, 1.0);
  p.output_times = {0.5, 0.2};
  CHECK_THROWS_AS(solve(p), std::invalid_argument);
  p.output_times = {2.0};
  CHECK_THROWS_AS(solve(p), std::invalid_argument);
  p.output_times = {};
  p.initial.phi_large = 1.5;
  CHECK_THROWS_AS(solve(p), std::invalid_argument);
  p.initial.phi_large = 0.5;
  p.rtol = 0.0;
  CHECK_THROWS_AS(solve(p), std::invalid_argument);
}

TEST_CASE("A failing integration throws SolverError naming the routine and flag", "[continuum][solve]") {
  // q = 1e308 makes the right-hand side overflow: CVODE's error test and Newton iteration fail
  // at ever smaller steps and it gives up with a negative flag.
  PdeParams p = make_case(1e308, 0.1, 0.5, InitialKind::inverse, 20, 1.0);
  p.integrator = Integrator::cvode;
  try {
    solve(p);
    FAIL("no exception");
  } catch (const sift::SolverError& e) {
    CHECK(e.name() == "CVode");
    CHECK(e.flag() < 0);
    CHECK(std::string(e.what()).find("CV_") != std::string::npos);
  }
}
