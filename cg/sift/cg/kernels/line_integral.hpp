#pragma once
// Line integrals of a 1D kernel, the z-profile form of the paper's psi_ij. For the segment from a
// point at height z_a to one at z_b (the branch vector's z-component is z_a - z_b),
//   psi(z) = int_0^1 l(z - z_a + s (z_a - z_b)) ds = (L(z - z_b) - L(z - z_a)) / (z_a - z_b),
// closed-form through the antiderivative. As z_a - z_b -> 0 the quotient loses digits (relative
// error ~ eps c / |z_a - z_b|) while the midpoint value l(z - (z_a + z_b)/2) becomes exact to
// O((z_a - z_b)^2 l''), so below flat_threshold * cutoff the midpoint is used; the two errors
// balance near 1e-5 c at about 1e-11 relative.
#include <cmath>

namespace sift::cg {

inline constexpr double flat_threshold = 1e-5;

// psi(z) for the segment a -> b, with u_a = z - z_a and u_b = z - z_b.
template <class K>
double line_average(const K& k, double u_a, double u_b) {
  const double du = u_b - u_a;  // = z_a - z_b = b_z
  if (std::abs(du) < flat_threshold * k.cutoff()) return k.value(0.5 * (u_a + u_b));
  return (k.antiderivative(u_b) - k.antiderivative(u_a)) / du;
}

// d psi / dz = (l(z - z_b) - l(z - z_a)) / (z_a - z_b), the midpoint derivative when flat.
template <class K>
double line_average_derivative(const K& k, double u_a, double u_b) {
  const double du = u_b - u_a;
  if (std::abs(du) < flat_threshold * k.cutoff()) return k.derivative(0.5 * (u_a + u_b));
  return (k.value(u_b) - k.value(u_a)) / du;
}

// Semi-infinite line from z_a straight down: int_0^inf l(z - z_a + s) ds = 1 - L(z - z_a).
template <class K>
double downward_integral(const K& k, double u_a) {
  return 1.0 - k.antiderivative(u_a);
}

}  // namespace sift::cg
