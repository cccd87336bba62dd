#pragma once
// Small scenes for the DEM tests.
#include "sift/dem/engine.hpp"

#include <Eigen/Core>
#include <cmath>

namespace sift::dem::test {

// A gravity-free periodic box without floor wall.
inline Scene empty_box(double length = 20.0, double width = 20.0) {
  Scene s;
  s.length = length;
  s.width = width;
  s.gravity = Eigen::Vector3d::Zero();
  s.floor_wall = false;
  return s;
}

inline void add(Scene& s, int species, Eigen::Vector3d x, Eigen::Vector3d v = Eigen::Vector3d::Zero(),
                Eigen::Vector3d w = Eigen::Vector3d::Zero()) {
  s.position.push_back(x);
  s.velocity.push_back(v);
  s.omega.push_back(w);
  s.species.push_back(species);
}

inline double radius_of(int species, double size_ratio) { return species == 1 ? 0.5 * size_ratio : 0.5; }

// Total kinetic energy, translational and rotational, of the flowing particles.
inline double kinetic_energy(const Engine& e) {
  const auto v = e.velocities();
  const auto w = e.angular_velocities();
  const auto m = e.masses();
  const auto a = e.radii();
  const auto sp = e.species();
  double k = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (sp[i] == 2) continue;
    k += 0.5 * m[i] * v[i].squaredNorm() + 0.5 * 0.4 * m[i] * a[i] * a[i] * w[i].squaredNorm();
  }
  return k;
}

// A small 25-degree chute with stiff contacts (t_c = 0.005, dt = t_c/10): 389 particles poured
// onto the base; it lands within 2 500 steps and flows slowly, so its lists last long.
inline DemParams small_chute(int threads) {
  DemParams p;
  p.n_small = 300;
  p.n_large = 89;
  p.length = 12.0;
  p.width = 6.0;
  p.angle_deg = 25.0;
  p.time_step = p.contact_time / 10.0;
  p.fill_fraction = 0.3;
  p.threads = threads;
  p.seed = 11;
  return p;
}

}  // namespace sift::dem::test
