#pragma once
// Lucy kernel in one dimension (DESIGN §3): the paper's coarse-graining function restricted to a
// z-profile. With cutoff c = 2w and s = |u|/c,
//   l(u) = 5/(4c) (1 - 6s^2 + 8s^3 - 3s^4) = 5/(4c) (1-s)^3 (1+3s)   for s < 1, 0 otherwise,
// so that  int l du = 1, l is C^2 at |u| = c, and its antiderivative is a polynomial:
//   L(u) = int_{-inf}^u l = 1/2 + sign(u) 5/4 (s - 2s^3 + 2s^4 - 3/5 s^5),  L = 0 below -c, 1 above c.
// Written branch-free (selects, no early returns) so the grid loops that call it vectorise.
#include <algorithm>
#include <cmath>

namespace sift::coupling::cg {

struct LucyKernel {
  double c;      // cutoff
  double inv_c;

  explicit LucyKernel(double width) : c(2.0 * width), inv_c(1.0 / (2.0 * width)) {}

  double cutoff() const { return c; }

  double value(double u) const {
    const double s = std::min(std::abs(u) * inv_c, 1.0);
    const double t = 1.0 - s;
    return 1.25 * inv_c * t * t * t * (1.0 + 3.0 * s);
  }

  // dl/du = -sign(u) 15/c^2 s (1-s)^2.
  double derivative(double u) const {
    const double s = std::min(std::abs(u) * inv_c, 1.0);
    const double t = 1.0 - s;
    const double d = -15.0 * inv_c * inv_c * s * t * t;
    return u < 0.0 ? -d : d;
  }

  // Exactly 0 and 1 outside the support (explicit selects, not the polynomial at s = 1), so that
  // a contribution "L = 1 above the support" can be added as a step without round-off.
  double antiderivative(double u) const {
    const double s = std::min(std::abs(u) * inv_c, 1.0);
    const double half = 1.25 * s * (1.0 - s * s * (2.0 - s * (2.0 - 0.6 * s)));
    const double l = u < 0.0 ? 0.5 - half : 0.5 + half;
    return u >= c ? 1.0 : (u <= -c ? 0.0 : l);
  }
};

}  // namespace sift::coupling::cg
