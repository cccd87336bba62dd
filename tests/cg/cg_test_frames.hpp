#pragma once
// Configurations for the coarse-graining tests: dense random packings with arbitrary (not
// physical) pair forces, listed once per pair so that f_ji = -f_ij holds by construction, with
// same-species, interspecies, base and floor-wall contacts, exactly flat and nearly flat contact
// lines, contacts listed with the base particle first, and periodic images in x and y.
#include <Eigen/Core>
#include <cmath>
#include <random>

#include "sift/cg/contact_point.hpp"
#include "sift/cg/frame.hpp"

namespace sift::cg::testing {

inline Frame random_frame(unsigned seed, int n_flowing = 120, int n_base = 12) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Frame f;
  f.t = 0.0;
  f.length_x = 4.0;
  f.length_y = 3.0;
  f.area = f.length_x * f.length_y;
  const double theta = 25.0 * M_PI / 180.0;
  f.gravity = Eigen::Vector3d(std::sin(theta), 0.0, -std::cos(theta));
  auto add = [&](const Eigen::Vector3d& r, int species) {
    const double a = species == large ? 0.75 : 0.5;
    f.position.push_back(r);
    f.radius.push_back(a);
    f.mass.push_back(species == large ? 3.375 : 1.0);
    f.species.push_back(species);
    f.velocity.push_back(species == base ? Eigen::Vector3d::Zero()
                                         : Eigen::Vector3d(2.0 + gauss(rng), 0.3 * gauss(rng),
                                                           0.3 * gauss(rng)));
  };
  for (int n = 0; n < n_base; ++n)
    add({f.length_x * u01(rng), f.length_y * u01(rng), 0.2 * (u01(rng) - 0.5)}, base);
  for (int n = 0; n < n_flowing; ++n)
    add({f.length_x * u01(rng), f.length_y * u01(rng), 0.3 + 5.0 * u01(rng)},
        u01(rng) < 0.4 ? large : small);
  // Exactly flat and nearly flat pairs (b_z = 0 and b_z ~ 1e-4 a), one of each species pairing.
  add({1.0, 1.0, 2.0}, small);
  add({1.8, 1.0, 2.0}, large);
  add({2.5, 2.0, 3.0}, small);
  add({2.5, 2.8, 3.0 + 1e-4}, small);
  add({0.2, 2.9, 4.0}, large);
  add({0.2, 0.1, 4.0 + 3e-6}, small);  // across the periodic boundary in y

  auto nearest = [&](Eigen::Vector3d d) {
    d.x() -= f.length_x * std::round(d.x() / f.length_x);
    d.y() -= f.length_y * std::round(d.y() / f.length_y);
    return d;
  };
  const int n = static_cast<int>(f.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (f.species[i] == base && f.species[j] == base) continue;
      const Eigen::Vector3d d = nearest(f.position[i] - f.position[j]);
      const double reach = f.radius[i] + f.radius[j];
      if (d.norm() >= reach) continue;
      // Listed either way round (so base particles come first in some contacts); the contact
      // point is computed in the first particle's image.
      const bool swap = u01(rng) < 0.5;
      Contact c;
      c.i = swap ? j : i;
      c.j = swap ? i : j;
      const Eigen::Vector3d r_first = f.position[c.i];
      const Eigen::Vector3d r_second = swap ? Eigen::Vector3d(f.position[j] + d)
                                            : Eigen::Vector3d(f.position[i] - d);
      c.point = contact_point(r_first, f.radius[c.i], r_second, f.radius[c.j]);
      c.force = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng) - 1.0);
      f.contacts.push_back(c);
    }
    if (f.species[i] != base && f.position[i].z() < f.radius[i]) {
      Contact c;
      c.i = i;
      c.j = Contact::floor_wall;
      c.point = wall_contact_point(f.position[i], f.radius[i]);
      c.force = Eigen::Vector3d(gauss(rng), gauss(rng), 3.0 + gauss(rng));
      f.contacts.push_back(c);
    }
  }
  return f;
}

// Total force on each particle: contact forces (f_ij on i, -f_ij on j) plus gravity.
inline std::vector<Eigen::Vector3d> total_forces(const Frame& f) {
  std::vector<Eigen::Vector3d> F(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) F[i] = f.mass[i] * f.gravity;
  for (const Contact& c : f.contacts) {
    F[c.i] += c.force;
    if (c.j >= 0) F[c.j] -= c.force;
  }
  return F;
}

}  // namespace sift::cg::testing
