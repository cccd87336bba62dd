#pragma once
// One instant of a particle system as the coarse-graining sees it: whichever code produced it
// (sift's own DEM, a stored HDF5 frame, MercuryDPM or LAMMPS output). Scaled units.
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "sift/species.hpp"

namespace sift::cg {


// A touching pair, listed once. force is the force on i from j (the force on j is -force).
// j >= 0 indexes another particle (flowing or base); j == floor_wall is the flat wall at z = 0.
struct Contact {
  static constexpr int floor_wall = sift::floor_wall;
  int i = 0;
  int j = 0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // contact point c_ij (DESIGN §2)
};

struct Frame {
  double t = 0.0;
  double area = 1.0;  // periodic area A = L_x L_y the z-profiles are averaged over
  // Periodic lengths L_x, L_y, used only to bring branch vectors r_i - c_ij to the nearest image
  // (their x, y components enter the stress tensor); 0 = contact points already in r_i's image.
  double length_x = 0.0;
  double length_y = 0.0;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> position;  // any periodic image; only z enters the profiles
  std::vector<Eigen::Vector3d> velocity;
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<int> species;  // Species: small, large or base (base never flows)
  std::vector<Contact> contacts;
  std::size_t size() const { return position.size(); }

  // The nearest periodic image of a separation d, in x and y where length_x, length_y > 0: the
  // one minimum image of every frame consumer (the engine's own is dem::Box).
  Eigen::Vector3d nearest_image(Eigen::Vector3d d) const {
    if (length_x > 0.0 && std::abs(d.x()) > 0.5 * length_x)
      d.x() -= length_x * std::nearbyint(d.x() / length_x);
    if (length_y > 0.0 && std::abs(d.y()) > 0.5 * length_y)
      d.y() -= length_y * std::nearbyint(d.y() / length_y);
    return d;
  }
};

}  // namespace sift::cg
