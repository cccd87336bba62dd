// The failure detector tells broken physics from soft contacts (Engine, "Failure detector"):
// a soft collision whose overlap goes far past the old 10% stop completes with the closed-form
// rebound and peak overlap; a time step beyond the integrator's stability stops the run, naming
// the cause; the overlap watch's rules on synthetic overlap histories.
#include "dem/dem_test_util.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

using namespace sift::dem;
using sift::dem::test::add;
using sift::dem::test::empty_box;
using Eigen::Vector3d;

TEST_CASE("overlap watch: a collision's rise and fall passes, growth past a contact time and "
          "overlaps past the limit do not", "[dem][failure]") {
  OverlapWatch w;
  w.growth_limit = 50;  // a short limit, to see the rules
  // A collision: overlap 0.3 sin(pi t / t_c) over 50 steps, rising for 25 of them.
  for (int k = 0; k <= 50; ++k)
    REQUIRE(w.observe(0.3 * std::sin(M_PI * k / 50.0)) == OverlapWatch::Verdict::ok);
  CHECK(w.peak == Approx(0.3).epsilon(1e-3));
  // Below `watch`, growth is never counted (a heap loading a contact slowly).
  w.clear();
  for (int k = 0; k < 500; ++k) REQUIRE(w.observe(0.19 * k / 500.0) == OverlapWatch::Verdict::ok);
  // Above it, growth at every step for longer than t_c/dt steps is a blow-up.
  w.clear();
  OverlapWatch::Verdict v = OverlapWatch::Verdict::ok;
  int k = 0;
  for (; k < 200 && v == OverlapWatch::Verdict::ok; ++k) v = w.observe(0.21 + 0.001 * k);
  CHECK(v == OverlapWatch::Verdict::keeps_growing);
  CHECK(k == 51);  // growth counts 1, 2, ... from the first observation (0.21 > 0): 51 > 50
  w.clear();
  CHECK(w.observe(0.49) == OverlapWatch::Verdict::ok);
  CHECK(w.observe(0.51) == OverlapWatch::Verdict::above_limit);
  w.clear();
  CHECK(w.observe(std::numeric_limits<double>::quiet_NaN()) == OverlapWatch::Verdict::above_limit);
}

TEST_CASE("overlap watch: an enduring contact loaded for several contact times is not a blow-up, "
          "growth past 2 sqrt(d_s/g) is", "[dem][failure]") {
  // The paper's soft scene: t_c = 4e-4 s = 0.0511 sqrt(d_s/g) at d_s = 0.6 mm, dt = t_c/50.
  const double tc = 4e-4 / std::sqrt(0.6e-3 / 9.81), dt = tc / 50;
  OverlapWatch w;
  w.growth_limit = OverlapWatch::growth_limit_steps(tc, dt);
  CHECK(w.growth_limit == std::llround(2.0 / dt));  // 2 sqrt(d_s/g), not t_c, decides here
  // What the d_l/d_s = 2 scene's flow did: 225 steps (4.5 t_c) of growth from 20% to 26%.
  for (int k = 0; k < 225; ++k)
    REQUIRE(w.observe(0.2 + 0.06 * (k + 1) / 225.0) == OverlapWatch::Verdict::ok);
  // An overlap that closes for 2 sqrt(d_s/g), 39 contact times, does not rebound: stop.
  w.clear();
  OverlapWatch::Verdict v = OverlapWatch::Verdict::ok;
  long long k = 0;
  for (; k < 10 * w.growth_limit && v == OverlapWatch::Verdict::ok; ++k)
    v = w.observe(0.21 + 0.2 * k / (10.0 * w.growth_limit));
  CHECK(v == OverlapWatch::Verdict::keeps_growing);
  CHECK(k == w.growth_limit + 1);
  // A stiff contact law (t_c = 2 sqrt(d_s/g) or more): the contact time is the limit.
  CHECK(OverlapWatch::growth_limit_steps(4.0, 0.08) == 50);
}

TEST_CASE("a soft head-on collision overlapping 15% of d completes with the closed-form peak "
          "and rebound", "[dem][failure]") {
  DemParams p;
  p.contact_time = 0.05;  // the paper's 4e-4 s at d_s = 0.6 mm
  p.restitution = 0.6;
  p.time_step = p.contact_time / 500;  // resolves the rebound to 0.1%
  Scene s = empty_box();
  const double v = 12.0;  // relative approach speed
  add(s, 0, Vector3d(10, 10, 5.0), Vector3d(0, 0, 0.5 * v));
  add(s, 0, Vector3d(10, 10, 6.0 + 1e-6), Vector3d(0, 0, -0.5 * v));
  Engine e(p, s);
  REQUIRE_NOTHROW(e.advance(2000));  // 4 t_c: in, out and apart
  // x'' = -(k/m) x - (g/m) x', x(0) = 0, x'(0) = v: x = v/w_d e^{-b t} sin(w_d t) with
  // w_d = pi/t_c, b = -ln(r_c)/t_c; the peak is at tan(w_d t) = w_d/b.
  const double wd = M_PI / p.contact_time, b = -std::log(p.restitution) / p.contact_time;
  const double ts = std::atan(wd / b) / wd;
  const double peak = v / wd * std::exp(-b * ts) * std::sin(wd * ts);
  REQUIRE(peak > 0.14);  // past the old stop at 10% of the diameter
  CHECK(e.peak_overlap() == Approx(peak).epsilon(0.01));
  const auto vel = e.velocities();
  CHECK((vel[1].z() - vel[0].z()) == Approx(p.restitution * v).epsilon(0.005));
}

TEST_CASE("a time step beyond the integrator's stability stops the run and names the cause",
          "[dem][failure]") {
  // Undamped contacts (r_c = 1): velocity Verlet is unstable for w dt > 2, w = pi/t_c, so
  // dt = 0.8 t_c pumps energy into every contact. A particle resting on the floor is enough.
  DemParams p;
  p.contact_time = 0.05;
  p.restitution = 1.0;
  p.time_step = 0.8 * p.contact_time;
  p.allow_large_time_step = true;
  Scene s = empty_box();
  s.floor_wall = true;
  s.gravity = Vector3d(0, 0, -1);
  add(s, 0, Vector3d(10, 10, 0.5), Vector3d(0, 0, -0.05));
  add(s, 0, Vector3d(5, 5, 0.5), Vector3d(0, 0, 0));
  Engine e(p, s);
  try {
    e.advance(2000);
    FAIL("no error");
  } catch (const sift::SimulationError& err) {
    const std::string what = err.what();
    INFO(what);
    CHECK(what.find("blow-up") != std::string::npos);
    CHECK((what.find("energy") != std::string::npos || what.find("overlap") != std::string::npos));
    CHECK(err.step() > 0);
  }
  // The same scene at dt = t_c/50 rests without complaint, and its energy never rises.
  p.time_step = p.contact_time / 50;
  p.restitution = 0.6;
  Engine calm(p, s);
  const double e0 = calm.energy().total();
  REQUIRE_NOTHROW(calm.advance(5000));
  CHECK(calm.energy().total() <= e0 + 1e-9);
}

TEST_CASE("settling brings a loose packing to rest at t = 0 without hard landings",
          "[dem][failure]") {
  DemParams p;
  p.n_small = 120;
  p.n_large = 36;
  p.length = 10;
  p.width = 6;
  p.contact_time = 0.05;
  p.time_step = p.contact_time / 50;
  p.seed = 3;
  Engine e(p);
  SettleOptions o;
  o.max_speed = 0.5;
  const SettleResult r = e.settle(o);
  CHECK(r.converged);
  CHECK(r.final_rms_speed < o.rest_speed);
  // Landing at most at max_speed: a head-on overlap of about v t_c / pi.
  CHECK(r.peak_overlap < 2 * o.max_speed * p.contact_time / M_PI + 0.01);
  CHECK(e.time() == 0.0);
  CHECK(e.step_count() == 0);
  for (const auto& v : e.velocities()) CHECK(v.norm() == 0.0);
  // On a level base at rest: nothing floats (every flowing particle below the loose fill's top).
  double top = 0;
  for (std::size_t i = 0; i < e.positions().size(); ++i) top = std::max(top, e.positions()[i].z());
  const double v_flow = (p.n_small + p.n_large * std::pow(p.size_ratio, 3)) * M_PI / 6.0;
  CHECK(top < v_flow / (p.fill_fraction * p.length * p.width));
}
