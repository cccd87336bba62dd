// The step's stability for damped contact modes (integrate/step_stability.hpp): the map's
// spectral radius against the hand-computed limits, the engine itself against the map on the
// two one-contact modes it has (a sphere pressed on the floor: normal; the same sphere's slip
// against the floor, translation and rotation coupled: tangential), and the packing guard.
#include "dem/dem_test_util.hpp"
#include "sift/dem/integrate/step_stability.hpp"
#include "sift/dem/scene/chute_scene.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace sift::dem;
using sift::dem::test::add;
using sift::dem::test::empty_box;
using Eigen::Vector3d;

TEST_CASE("step amplification: undamped neutral up to w dt = 2, a bare dashpot |1 - g dt|",
          "[dem][stability]") {
  // Velocity Verlet on x'' = -w^2 x is symplectic: |eigenvalues| = 1 while w dt < 2.
  for (double wdt : {0.1, 1.0, 1.9}) CHECK(step_amplification(wdt, 0.0) == Approx(1.0).epsilon(1e-12));
  CHECK(step_amplification(2.01, 0.0) > 1.05);
  // Without a spring the half-step velocity decays by 1 - g dt per step.
  CHECK(step_amplification(0.0, 3.0) == Approx(2.0).epsilon(1e-12));
  CHECK(step_amplification(0.0, 1.5) == Approx(1.0).epsilon(1e-12));  // the neutral position mode
  CHECK(step_amplification(0.0, 2.1) == Approx(1.1).epsilon(1e-12));
  // A damped oscillator well inside the limits decays.
  CHECK(step_amplification(0.2, 0.05) < 1.0);
}

namespace {

// The largest dt at which the mode (w, g) of one contact is stable, by bisection on the map.
double one_contact_limit(double w, double g) {
  double lo = 0.0, hi = 4.0 / w;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (step_amplification(w * mid, g * mid) <= 1.0 + 1e-9 ? lo : hi) = mid;
  }
  return lo;
}

DemParams contact_params(double restitution) {
  DemParams p;
  p.contact_time = 0.05;
  p.restitution = restitution;
  p.friction = 1e3;  // no sliding: the tangential spring's mode stays linear
  p.allow_large_time_step = true;
  return p;
}

// A sphere resting on the floor wall (no other particle near), started off its rest state by
// `dz` (normal) and `vx` (slip); returns the largest |overlap - rest overlap| and |slip| over
// the last tenth of `steps`, or a negative value if the engine stopped with a blow-up.
struct Motion {
  double normal = 0.0, slip = 0.0;
  bool blew_up = false;
};
Motion on_the_floor(const DemParams& p, double dz, double vx, int steps) {
  const double lr = std::log(p.restitution);
  const double kn_over_m = (M_PI * M_PI + lr * lr) / (p.contact_time * p.contact_time);
  const double rest = 1.0 / kn_over_m;  // m g / k_n, g = 1
  Scene s = empty_box();
  s.floor_wall = true;
  s.gravity = Vector3d(0, 0, -1);
  add(s, 0, Vector3d(10, 10, 0.5 - rest + dz), Vector3d(vx, 0, 0));
  Motion m;
  try {
    Engine e(p, s);
    for (int k = 0; k < steps; ++k) {
      e.step();
      if (k < steps - steps / 10) continue;
      const Vector3d x = e.positions()[0], v = e.velocities()[0], w = e.angular_velocities()[0];
      m.normal = std::max(m.normal, std::abs(0.5 - x.z() - rest));
      m.slip = std::max(m.slip, std::abs(v.x() - 0.5 * w.y()));  // contact point: v - a w x e_z
    }
  } catch (const sift::SimulationError&) {
    m.blew_up = true;
  }
  return m;
}

}  // namespace

TEST_CASE("the engine's step is stable for one contact's normal mode exactly where the map says",
          "[dem][stability]") {
  // Weak damping (r_c = 0.6): the limit is near w dt = 2. Against the floor m_ij = m.
  const DemParams base = contact_params(0.6);
  const double lr = std::log(base.restitution), tc = base.contact_time;
  const double limit = one_contact_limit(std::sqrt(M_PI * M_PI + lr * lr) / tc, -2.0 * lr / tc);
  INFO("one-contact limit dt = " << limit / tc << " t_c");
  const double dz = 1e-5;
  DemParams p = base;
  p.time_step = 0.95 * limit;
  const Motion inside = on_the_floor(p, dz, 0.0, 400);
  CHECK(!inside.blew_up);
  CHECK(inside.normal < 0.1 * dz);  // decayed
  p.time_step = 1.05 * limit;
  const Motion outside = on_the_floor(p, dz, 0.0, 400);
  CHECK((outside.blew_up || outside.normal > 100 * dz));
}

// The spring drives translation and rotation: 3.5/m for a solid sphere.
TEST_CASE("the engine's step is stable for one contact's tangential mode where the map says",
          "[dem][stability]") {
  // Strong damping (r_c = 1e-3): the tangential dashpot, 3.5 gamma_t/m, sets the limit, far below
  // the normal mode's.
  const DemParams base = contact_params(1e-3);
  const double lr = std::log(base.restitution), tc = base.contact_time;
  const double wn = std::sqrt(M_PI * M_PI + lr * lr) / tc, gn = -2.0 * lr / tc;
  const double limit = one_contact_limit(std::sqrt(3.5 * base.tangential_stiffness_ratio) * wn,
                                         3.5 * base.tangential_damping_ratio * gn);
  REQUIRE(limit < 0.4 * one_contact_limit(wn, gn));
  // Without the rotation's share (1/m instead of 3.5/m) the limit would be 3.5x larger, inside
  // the band tested here.
  INFO("one-contact tangential limit dt = " << limit / tc << " t_c");
  const double vx = 1e-4;
  DemParams p = base;
  p.time_step = 0.95 * limit;
  const Motion inside = on_the_floor(p, 0.0, vx, 2000);
  CHECK(!inside.blew_up);
  CHECK(inside.slip < 0.1 * vx);
  p.time_step = 1.05 * limit;
  const Motion outside = on_the_floor(p, 0.0, vx, 2000);
  CHECK((outside.blew_up || outside.slip > 100 * vx));
}

TEST_CASE("the packing guard refuses strongly damped contacts at t_c/50, names a step that passes",
          "[dem][stability]") {
  DemParams p;  // r_c = 0.6, t_c = 0.005, dt = t_c/50: far inside
  StepStability s = packing_step_stability(p);
  CHECK(s.stable);
  CHECK(s.radius < 1.0);  // every mode damped
  CHECK(check_chute_scene(p).empty());
  // r_c = 1e-6 (what blew up the quick case at t = 3): the tangential modes.
  p.restitution = 1e-6;
  s = packing_step_stability(p);
  CHECK_FALSE(s.stable);
  CHECK(std::string(s.part) == "tangential");
  CHECK(s.radius > 1.5);
  REQUIRE(check_chute_scene(p).size() == 1);
  CHECK(std::string(check_chute_scene(p)[0].field) == "time_step");
  // The step it names passes, and a step 1% longer does not.
  p.time_step = s.max_step_fraction * p.contact_time;
  CHECK(packing_step_stability(p).stable);
  p.time_step *= 1.01;
  CHECK_FALSE(packing_step_stability(p).stable);
  // Without tangential damping the same restitution is stable at t_c/50 (measured: no blow-up).
  p.time_step = p.contact_time / 50;
  p.tangential_damping_ratio = 0.0;
  CHECK(packing_step_stability(p).stable);
  // allow_large_time_step lifts the guard, as it lifts t_c/10.
  p.tangential_damping_ratio = 1.0;
  p.allow_large_time_step = true;
  CHECK(check_chute_scene(p).empty());
  // A stiffness ratio past any step: refused without a finite step to suggest.
  p.allow_large_time_step = false;
  p.restitution = 0.6;
  p.tangential_stiffness_ratio = 1e308;
  s = packing_step_stability(p);
  CHECK_FALSE(s.stable);
  CHECK(s.max_step_fraction < 1e-100);
  CHECK(step_amplification(HUGE_VAL, 0.0) == HUGE_VAL);
}
