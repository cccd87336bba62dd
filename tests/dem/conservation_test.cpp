// Conservation without gravity and damping in a periodic box: pair forces are equal and opposite
// (total momentum to round-off) and velocity Verlet conserves energy (no drift beyond 1e-5).
#include "dem/dem_test_util.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace sift::dem;
using sift::dem::test::add;
using sift::dem::test::empty_box;
using Eigen::Vector3d;

namespace {

// A 2D periodic gas in the plane z = 5: forces stay in the plane, so nothing leaves the open z
// direction. Small and large particles on a jittered lattice, random in-plane velocities with
// zero total momentum.
Scene planar_gas(double friction_spin) {
  Scene s = empty_box(12.0, 12.0);
  Rng rng(7);
  std::vector<Vector3d> x, v;
  std::vector<int> sp;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) {
      x.emplace_back(2.0 * a + 1.0 + rng.uniform(-0.2, 0.2), 2.0 * b + 1.0 + rng.uniform(-0.2, 0.2), 5.0);
      v.emplace_back(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.0);
      sp.push_back((a + b) % 3 == 0 ? 1 : 0);
    }
  Vector3d p = Vector3d::Zero();
  double m = 0;
  const double ml = 1.5 * 1.5 * 1.5;
  for (std::size_t k = 0; k < x.size(); ++k) {
    p += (sp[k] == 1 ? ml : 1.0) * v[k];
    m += sp[k] == 1 ? ml : 1.0;
  }
  for (auto& vk : v) vk -= p / m;
  for (int species : {0, 1})
    for (std::size_t k = 0; k < x.size(); ++k)
      if (sp[k] == species) add(s, species, x[k], v[k], Vector3d(0, 0, friction_spin * rng.uniform(-1, 1)));
  return s;
}

Vector3d momentum(const Engine& e) {
  const auto v = e.velocities();
  const auto m = e.masses();
  Vector3d p = Vector3d::Zero();
  for (std::size_t k = 0; k < v.size(); ++k) p += m[k] * v[k];
  return p;
}

// Kinetic energy plus the normal springs' energy 1/2 k_n delta^2 (mu = 0: no tangential springs).
double energy(const Engine& e) {
  double u = sift::dem::test::kinetic_energy(e);
  const auto x = e.positions();
  const auto a = e.radii();
  const auto sp = e.species();
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      Vector3d d = x[i] - x[j];
      d.x() -= e.length() * std::round(d.x() / e.length());
      d.y() -= e.width() * std::round(d.y() / e.width());
      const double delta = a[i] + a[j] - d.norm();
      if (delta > 0) u += 0.5 * e.pair_table()(sp[i], sp[j]).kn * delta * delta;
    }
  return u;
}

}  // namespace

TEST_CASE("no gravity, no damping, periodic box: momentum to round-off, energy drift < 1e-5",
          "[dem][conservation]") {
  DemParams p;
  p.restitution = 1.0;
  p.friction = 0.0;
  p.contact_time = 0.005;
  // Each collision starts and ends between steps (the force has a kink at delta = 0), which
  // leaves a small energy error per collision of random sign: t_c/250 keeps their sum small.
  p.time_step = p.contact_time / 250.0;
  Engine e(p, planar_gas(0.0));
  const double e0 = energy(e);
  const Vector3d p0 = momentum(e);
  double p_scale = 0;
  for (const auto& v : e.velocities()) p_scale += v.norm() * 1.5 * 1.5 * 1.5;
  double max_drift = 0;
  for (int block = 0; block < 100; ++block) {
    e.advance(1000);
    max_drift = std::max(max_drift, std::fabs(energy(e) - e0) / e0);
    REQUIRE((momentum(e) - p0).norm() < 1e-13 * p_scale);
  }
  INFO("energy " << e0 << ", max relative deviation " << max_drift << ", rebuilds "
                 << e.rebuild_count());
  CHECK(e.step_count() == 100000);
  CHECK(e.rebuild_count() > 10);
  CHECK(max_drift < 1e-5);
}

TEST_CASE("friction and rotation: momentum conserved to round-off", "[dem][conservation]") {
  DemParams p;
  p.restitution = 0.8;
  p.friction = 0.5;
  p.time_step = p.contact_time / 50.0;
  Engine e(p, planar_gas(2.0));
  const Vector3d p0 = momentum(e);
  const double k0 = sift::dem::test::kinetic_energy(e);
  double p_scale = 0;
  for (const auto& v : e.velocities()) p_scale += v.norm() * 1.5 * 1.5 * 1.5;
  for (int block = 0; block < 20; ++block) {
    e.advance(1000);
    REQUIRE((momentum(e) - p0).norm() < 1e-13 * p_scale);
  }
  CHECK(sift::dem::test::kinetic_energy(e) < k0);  // dissipative, and it did collide
}
