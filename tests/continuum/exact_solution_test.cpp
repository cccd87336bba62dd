#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

#include "sift/continuum/exact/cole_hopf.hpp"
#include "sift/continuum/exact/exact_solution.hpp"
#include "sift/continuum/exact/hyperbolic.hpp"
#include "sift/continuum/exact/steady_diffusive.hpp"

using namespace sift::continuum;

namespace {
double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }
}  // namespace

TEST_CASE("A: pure layers grow at the shock speeds and meet at t = h/q, z = phi_s h", "[continuum][exact]") {
  // Dimensional: q = 2, h = 3, mean large fraction 0.3 (small 0.7).
  const ExactSolution a(ExactModel::homogeneous_hyperbolic, 2.0, 0.0, 3.0, 0.3);
  const double t = 0.5 * 3.0 / 2.0;  // scaled t = 0.5
  CHECK(a.phi_large(0.5 * 0.7 * 0.5 * 3.0, t) == 0.0);    // inside the pure small layer
  CHECK(a.phi_large(1.5, t) == Approx(0.3));               // core
  CHECK(a.phi_large(3.0 - 0.5 * 0.3 * 3.0 * 0.5, t) == 1.0);  // pure large layer on top
  const Grid g(3.0, 37);
  for (double s : {0.0, 0.2, 0.77, 1.0, 3.0}) CHECK(mean(a.cell_averages(g, s * 1.5)) == Approx(0.3));
  const auto late = a.cell_averages(Grid(3.0, 10), 10.0);  // segregated at z = 0.7 h
  CHECK(late[6] == Approx(0.0).margin(1e-14));
  CHECK(late[7] == Approx(1.0).margin(1e-14));
}

TEST_CASE("B: fan, curved shocks and complete segregation at t_seg conserve mass", "[continuum][exact]") {
  for (double phi_l : {0.3, 0.5, 0.8}) {
    const ExactSolution b(ExactModel::inverse_hyperbolic, 1.0, 0.0, 1.0, phi_l);
    const double t_seg = exact::inverse_segregation_time(1.0 - phi_l);
    CHECK(t_seg == Approx(1.0 + 2.0 * std::sqrt(phi_l * (1.0 - phi_l))));
    for (double t : {0.0, 0.1, 0.25, 0.6, 0.9, 1.3, 0.999 * t_seg, t_seg, 5.0})
      CHECK(mean(b.cell_averages(Grid(1.0, 101), t)) == Approx(phi_l).margin(1e-14));
    // The fan is linear: phi^l = (1 - xi/t)/2 about the interface z_i = phi_l.
    CHECK(b.phi_large(phi_l + 0.05, 0.1) == Approx(0.25));
  }
  // Curved upper shock of the reference: z_u = z_i + 2 sqrt(phi0 t) - t, pure large above.
  const double phi0 = 0.5, t = 0.8, z_u = 0.5 + 2.0 * std::sqrt(phi0 * t) - t;
  const ExactSolution b(ExactModel::inverse_hyperbolic, 1.0, 0.0, 1.0, 0.5);
  CHECK(b.phi_large(z_u + 1e-9, t) == 1.0);
  CHECK(b.phi_large(z_u - 1e-9, t) < 0.5);
}

TEST_CASE("C: steady state has the right mean, limits and exact cell averages", "[continuum][exact]") {
  for (double Pe : {1e-2, 1.0, 100.0, 1e4, 1e6}) {
    for (double phi_s : {0.01, 0.5, 0.99}) {
      const exact::SteadyDiffusive c(Pe, phi_s);
      CHECK(c.average_large(0.0, 1.0) == Approx(1.0 - phi_s).epsilon(1e-12));
      // Cell averages add up to the mean on any grid, and each lies in [0, 1].
      double sum = 0.0;
      for (int i = 0; i < 1000; ++i) {
        const double v = c.average_large(i / 1000.0, (i + 1) / 1000.0);
        CHECK((v >= 0.0 && v <= 1.0));
        sum += v / 1000.0;
      }
      CHECK(sum == Approx(1.0 - phi_s).epsilon(1e-10));
    }
  }
  // The reference's formula, for phi^s, at moderate Pe.
  const double Pe = 7.0, p0 = 0.4, z = 0.3;
  const double A = 1.0 - std::exp(-p0 * Pe), E = std::exp((1.0 - p0) * Pe) - 1.0;
  const double phi_s = A / (A + E * std::exp(-Pe * (1.0 - z)));
  CHECK(exact::SteadyDiffusive(Pe, p0).phi_large(z) == Approx(1.0 - phi_s).epsilon(1e-13));
  // Pe -> infinity: the step at z = phi_s.
  CHECK(exact::SteadyDiffusive(1e6, 0.4).phi_large(0.39) < 1e-100);
  CHECK(exact::SteadyDiffusive(1e6, 0.4).phi_large(0.41) == Approx(1.0));
}

TEST_CASE("D: Cole-Hopf series starts uniform, conserves mass and relaxes to C", "[continuum][exact]") {
  for (double Pe : {1e-2, 1.0, 10.0, 100.0, 1000.0}) {
    const double phi_s = 0.5;
    const exact::ColeHopf d(Pe, phi_s);
    const auto early = d.cell_averages_large(200, 1e-6);
    CHECK(mean(early) == Approx(0.5).epsilon(1e-12));
    CHECK(early[100] == Approx(0.5).margin(1e-9));
    const auto mid = d.cell_averages_large(200, 0.3);
    CHECK(mean(mid) == Approx(0.5).epsilon(1e-12));
    // The slowest mode decays like exp(-(pi^2/Pe + Pe/4) t); after the transient (and, for
    // large Pe, after the shocks of A have met at t = 1) only C remains.
    const double t_late = 2.0 + 40.0 / (M_PI * M_PI / Pe + Pe / 4.0);
    const auto late = d.cell_averages_large(200, t_late);
    const exact::SteadyDiffusive c(Pe, phi_s);
    for (int i = 0; i < 200; i += 7) CHECK(late[i] == Approx(c.average_large(i / 200.0, (i + 1) / 200.0)).margin(1e-10));
  }
  // Off-centre mean, moderate Pe: still mass-conserving.
  const exact::ColeHopf d(20.0, 0.2);
  CHECK(mean(d.cell_averages_large(300, 0.05)) == Approx(0.8).epsilon(1e-12));
  // At large Pe D approaches A away from the shocks.
  const ExactSolution dd(ExactModel::cole_hopf, 1.0, 1e-3, 1.0, 0.5);
  CHECK(dd.phi_large(0.5, 0.5) == Approx(0.5).margin(1e-6));
  CHECK(dd.phi_large(0.1, 0.5) < 1e-6);
  CHECK(dd.phi_large(0.9, 0.5) > 1.0 - 1e-6);
}

TEST_CASE("exact_solution_for recognises A-D and the dimensional scaling", "[continuum][exact]") {
  PdeParams p;
  p.q = 2.0;
  p.h = 4.0;
  p.D = 0.0;
  p.initial.kind = InitialKind::uniform;
  p.initial.phi_large = 0.25;
  auto e = exact_solution_for(p);
  REQUIRE(e);
  CHECK(e->name() == "A");
  CHECK(e->scaled_time(1.0) == Approx(0.5));
  p.initial.kind = InitialKind::inverse;
  CHECK(exact_solution_for(p)->name() == "B");
  p.initial.kind = InitialKind::normal;
  CHECK(exact_solution_for(p)->name() == "segregated");
  p.initial.kind = InitialKind::profile;
  CHECK_FALSE(exact_solution_for(p));
  p.D = 0.8;  // Pe = q h / D = 10
  p.initial.kind = InitialKind::uniform;
  e = exact_solution_for(p);
  REQUIRE(e);
  CHECK(e->name() == "D");
  CHECK(e->peclet() == Approx(10.0));
  CHECK(e->valid_from() < 1e-8);  // the series' modes suffice almost at once
  CHECK(e->applies_at(0.0));
  {
    // Far out in Pe the series cannot be summed: no exact solution is claimed (at Pe = 1e200
    // its coefficients overflowed and sift pde printed NaN errors).
    auto far = p;
    far.initial.phi_large = 0.5;  // a = Pe (phi - 1/2) = 0: only the Pe bound refuses
    far.D = far.q * far.h / 1e13;
    CHECK_FALSE(exact_solution_for(far));
    far.D = 1e-200;
    CHECK_FALSE(exact_solution_for(far));
    far.D = far.q * far.h / 1e9;  // still summed, from 4e-2 h/q on, with finite values
    const auto d = exact_solution_for(far);
    REQUIRE(d);
    CHECK(d->valid_from() > 1e-2 * far.h / far.q);
    CHECK_FALSE(d->applies_at(0.5 * d->valid_from()));
    for (double z : {0.01, 0.5, 0.99})
      CHECK(std::isfinite(d->phi_large(z * far.h, 2.0 * d->valid_from())));
  }
  p.initial.kind = InitialKind::inverse;
  e = exact_solution_for(p);
  REQUIRE(e);
  CHECK(e->name() == "C");
  CHECK(e->valid_from() > 0.0);
  p.q_profile = {{0.0, 4.0}, {1.0, 2.0}};
  CHECK_FALSE(exact_solution_for(p));
}
