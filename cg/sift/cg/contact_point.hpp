#pragma once
// Contact point of two spheres (DESIGN §2): c_ij = r_i - (a_i - delta_ij / 2) n_ij, with
// n_ij = r_ij / |r_ij| and delta_ij = a_i + a_j - |r_ij|. Written in the equivalent symmetric form
//   c_ij = (r_i + r_j) / 2 - (a_i - a_j) / 2 n_ij,
// which is invariant under i <-> j term by term, so c_ij == c_ji bit for bit and the point lies on
// the centre line. r_j must be the image of j nearest to r_i. For use where a code's output has no
// contact points (and by the tests); sift's DEM computes the same formula.
#include <Eigen/Core>

namespace sift::cg {

inline Eigen::Vector3d contact_point(const Eigen::Vector3d& r_i, double a_i,
                                     const Eigen::Vector3d& r_j, double a_j) {
  const Eigen::Vector3d r_ij = r_i - r_j;
  const Eigen::Vector3d n_ij = r_ij / r_ij.norm();
  return 0.5 * (r_i + r_j) + (0.5 * (a_j - a_i)) * n_ij;
}

// Contact point with the floor wall z = 0 under a sphere at r_i (overlap delta = a_i - z_i): the
// same rule with n = e_z, c = r_i - (a_i - delta / 2) e_z, the middle of the overlap as for two
// spheres.
inline Eigen::Vector3d wall_contact_point(const Eigen::Vector3d& r_i, double a_i) {
  const double delta = a_i - r_i.z();
  return {r_i.x(), r_i.y(), r_i.z() - (a_i - 0.5 * delta)};
}

}  // namespace sift::cg
