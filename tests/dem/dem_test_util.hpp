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

}  // namespace sift::dem::test
