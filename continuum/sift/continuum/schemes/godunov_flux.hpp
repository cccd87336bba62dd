#pragma once
// Exact Riemann (Godunov) flux of the segregation flux F(phi) = q phi (1 - phi), phi = phi^l.
//
// For q > 0, F is concave with its maximum q/4 at phi = 1/2. Godunov's flux for left/right
// states phi_L (below the face) and phi_R (above) is
//   phi_L <= phi_R:  min over [phi_L, phi_R] of F  = min(F(phi_L), F(phi_R))   (concave)
//   phi_L >  phi_R:  max over [phi_R, phi_L] of F  = q/4 if 1/2 lies in between, else the larger
// end value.  Physically: more large particles above than below (phi_L < phi_R) is the stable,
// shock-forming order of Gray & Thornton (2005) for phi^l; the opposite order opens into a fan.
// For q < 0 (F convex) min and max swap. The flux is Lipschitz, monotone (non-decreasing in
// phi_L, non-increasing in phi_R) and consistent, which is what keeps the scheme bounded.
#include <algorithm>

namespace sift::continuum {

// g(phi) = phi (1 - phi): F = q g.
inline double segregation_g(double phi) { return phi * (1.0 - phi); }

// Maximum of g over the interval between a and b.
inline double max_g_between(double a, double b) {
  const double lo = std::min(a, b), hi = std::max(a, b);
  if (lo <= 0.5 && 0.5 <= hi) return 0.25;
  return std::max(segregation_g(lo), segregation_g(hi));
}

inline double godunov_flux(double q, double phi_L, double phi_R) {
  const double g_min = std::min(segregation_g(phi_L), segregation_g(phi_R));
  const bool q_positive = q >= 0.0;
  if ((phi_L <= phi_R) == q_positive) return q * g_min;  // min of F over the interval
  return q * max_g_between(phi_L, phi_R);                  // max of F over the interval
}

}  // namespace sift::continuum
