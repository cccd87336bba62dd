#pragma once
// Face values of the cell averages for the high-resolution fluxes. Each returns the value at the
// upper face of the middle cell (phi_{i+1/2}^-) from phi_{i-1}, phi_i, phi_{i+1}; the value at
// the lower face (phi_{i-1/2}^+) is the same function applied to (phi_{i+1}, phi_i, phi_{i-1}).
//
// All results lie between phi_i and phi_{i+1} (a property the limiters guarantee and WENO3 is
// clipped to): with a monotone flux and a CFL-limited step the update is then a convex
// combination of neighbouring values, so 0 <= phi <= 1 is kept (Harten 1983).
#include <algorithm>
#include <cmath>

#include "sift/continuum/pde_params.hpp"

namespace sift::continuum {

// Limited slope phi(r) * Delta_+ written without the ratio r, so that Delta_+ = 0 is harmless.
inline double minmod_slope(double d_minus, double d_plus) {
  if (d_minus * d_plus <= 0.0) return 0.0;
  return std::abs(d_minus) < std::abs(d_plus) ? d_minus : d_plus;
}

inline double van_leer_slope(double d_minus, double d_plus) {
  const double p = d_minus * d_plus;
  if (p <= 0.0) return 0.0;
  return 2.0 * p / (d_minus + d_plus);
}

// Monotonised central (van Leer 1977): the central slope unless it would create an extremum.
inline double mc_slope(double d_minus, double d_plus) {
  if (d_minus * d_plus <= 0.0) return 0.0;
  const double central = 0.5 * (d_minus + d_plus);
  const double bound = 2.0 * std::min(std::abs(d_minus), std::abs(d_plus));
  return std::copysign(std::min(std::abs(central), bound), central);
}

template <Limiter L>
inline double limited_slope(double d_minus, double d_plus) {
  if constexpr (L == Limiter::minmod) return minmod_slope(d_minus, d_plus);
  else if constexpr (L == Limiter::van_leer) return van_leer_slope(d_minus, d_plus);
  else return mc_slope(d_minus, d_plus);
}

template <Limiter L>
inline double muscl_face(double phi_m, double phi_0, double phi_p) {
  return phi_0 + 0.5 * limited_slope<L>(phi_0 - phi_m, phi_p - phi_0);
}

// Third-order WENO (Jiang & Shu 1996, r = 2) with the smoothness indicators of the two linear
// candidates, then clipped into [phi_i, phi_{i+1}] to keep the scheme bounded.
inline double weno3_face(double phi_m, double phi_0, double phi_p) {
  constexpr double epsilon = 1e-12;
  const double beta0 = (phi_p - phi_0) * (phi_p - phi_0);  // candidate {i, i+1}
  const double beta1 = (phi_0 - phi_m) * (phi_0 - phi_m);  // candidate {i-1, i}
  const double a0 = (2.0 / 3.0) / ((epsilon + beta0) * (epsilon + beta0));
  const double a1 = (1.0 / 3.0) / ((epsilon + beta1) * (epsilon + beta1));
  const double v0 = 0.5 * (phi_0 + phi_p);
  const double v1 = 1.5 * phi_0 - 0.5 * phi_m;
  const double v = (a0 * v0 + a1 * v1) / (a0 + a1);
  return std::clamp(v, std::min(phi_0, phi_p), std::max(phi_0, phi_p));
}

}  // namespace sift::continuum
