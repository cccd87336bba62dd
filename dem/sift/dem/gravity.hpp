#pragma once
// Gravity on the inclined chute (DESIGN §1): g = |g| (sin theta, 0, -cos theta), x downslope,
// z normal to the base. The one place that turns the inclination into a direction.
#include <Eigen/Core>
#include <cmath>

namespace sift::dem {

// The direction of gravity (unit length) for an inclination in degrees.
inline Eigen::Vector3d gravity_direction(double angle_deg) {
  const double theta = angle_deg * M_PI / 180.0;
  return Eigen::Vector3d(std::sin(theta), 0.0, -std::cos(theta));
}

// g cos(theta) / |g|: the normal component that the overburden and eq. 9 use.
inline double gravity_normal(double angle_deg) { return -gravity_direction(angle_deg).z(); }

}  // namespace sift::dem
