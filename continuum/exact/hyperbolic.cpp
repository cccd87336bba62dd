#include "sift/continuum/exact/hyperbolic.hpp"

#include <cmath>

namespace sift::continuum::exact {

PiecewiseLinear segregated_small(double phi0) {
  PiecewiseLinear s;
  s.add(0.0, phi0, 1.0, 0.0);
  s.add(phi0, 1.0, 0.0, 0.0);
  return s;
}

PiecewiseLinear homogeneous_small(double phi0, double t) {
  if (t >= 1.0) return segregated_small(phi0);
  const double lower = phi0 * t;                  // lower shock: 1 below, phi0 above
  const double upper = 1.0 - (1.0 - phi0) * t;    // upper shock: phi0 below, 0 above
  PiecewiseLinear s;
  s.add(0.0, lower, 1.0, 0.0);
  s.add(lower, upper, phi0, 0.0);
  s.add(upper, 1.0, 0.0, 0.0);
  return s;
}

double inverse_segregation_time(double phi0) {
  const double r = std::sqrt(phi0) + std::sqrt(1.0 - phi0);
  return r * r;
}

PiecewiseLinear inverse_small(double phi0, double t) {
  const double z_i = 1.0 - phi0;
  PiecewiseLinear s;
  if (t <= 0.0) {
    s.add(0.0, z_i, 0.0, 0.0);
    s.add(z_i, 1.0, 1.0, 0.0);
    return s;
  }
  if (t >= inverse_segregation_time(phi0)) return segregated_small(phi0);
  // Below the fan: pure large (before the fan reaches the base) or, after it, pure small under
  // the lower curved shock. Above: pure small, or pure large over the upper curved shock.
  double lower_edge, below_value, upper_edge, above_value;
  if (t <= z_i) {
    lower_edge = z_i - t;
    below_value = 0.0;
  } else {
    lower_edge = z_i + t - 2.0 * std::sqrt((1.0 - phi0) * t);
    below_value = 1.0;
  }
  if (t <= phi0) {
    upper_edge = z_i + t;
    above_value = 1.0;
  } else {
    upper_edge = z_i + 2.0 * std::sqrt(phi0 * t) - t;
    above_value = 0.0;
  }
  // Fan phi^s = (1 + (z - z_i)/t)/2.
  s.add(0.0, lower_edge, below_value, 0.0);
  s.add(lower_edge, upper_edge, 0.5 * (1.0 - z_i / t), 0.5 / t);
  s.add(upper_edge, 1.0, above_value, 0.0);
  return s;
}

}  // namespace sift::continuum::exact
