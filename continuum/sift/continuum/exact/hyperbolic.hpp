#pragma once
// Exact solutions of the hyperbolic (D = 0) segregation equation of Gray & Thornton (2005), in the
// scaled variables of reference/segregation-exact.md (z/h, t q/h) and for the SMALL fraction
// phi^s, as written there; phi0 is the mean small fraction. Both are piecewise linear in z.
#include "sift/continuum/exact/piecewise_linear.hpp"

namespace sift::continuum::exact {

// A. Homogeneous start phi^s = phi0: pure small layer below the lower shock (speed phi0), pure
// large layer above the upper shock (speed phi0 - 1); they meet at t = 1, z = phi0.
PiecewiseLinear homogeneous_small(double phi0, double t);

// B. Inversely graded start (phi^s = 0 below z_i = 1 - phi0, 1 above): a centred fan, then curved
// shocks once it reaches the surface (t = phi0) or the base (t = 1 - phi0), complete segregation
// at t_seg = 1 + 2 sqrt(phi0 (1 - phi0)).
PiecewiseLinear inverse_small(double phi0, double t);
double inverse_segregation_time(double phi0);

// The segregated state itself (small below z = phi0), which is stationary: the t >= 1 limit of A.
PiecewiseLinear segregated_small(double phi0);

}  // namespace sift::continuum::exact
