#pragma once
// Lucy kernel in one dimension (DESIGN §3): the paper's coarse-graining function restricted to a
// z-profile. With cutoff c = 2w and s = |u|/c,
//   l(u) = 5/(4c) (1 - 6s^2 + 8s^3 - 3s^4) = 5/(4c) (1-s)^3 (1+3s)   for s < 1, 0 otherwise,
// so that  int l du = 1, l is C^2 at |u| = c, and its antiderivative is a polynomial:
//   L(u) = int_{-inf}^u l = 1/2 + sign(u) 5/4 (s - 2s^3 + 2s^4 - 3/5 s^5),  L = 0 below -c, 1 above c.
// Written branch-free (selects, no early returns) so the grid loops that call it vectorise.
#include <algorithm>
#include <array>
#include <cmath>

namespace sift::cg {

struct LucyKernel {
  static constexpr const char* name = "lucy";  // as the case file and /cg/kernel spell it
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

  // The same three functions as polynomials in u on each half of the support, coefficients of
  // u^0..u^5, for the binned evaluation (binned_points.hpp): f = 0 antiderivative, 1 value,
  // 2 derivative; side 0 for -c < u <= 0, 1 for 0 <= u < c. Expanded from the forms above with
  // s = |u|/c; only the odd powers of s change sign with u, so the halves differ in u^4 (L),
  // u^3 (l) and u^2 (l') alone.
  static constexpr int degree = 5;
  std::array<double, degree + 1> piece(int f, int side) const {
    const double k = side == 0 ? -1.0 : 1.0;
    const double i1 = inv_c, i2 = i1 * i1, i3 = i2 * i1, i4 = i3 * i1, i5 = i4 * i1;
    if (f == 0) return {0.5, 1.25 * i1, 0.0, -2.5 * i3, 2.5 * k * i4, -0.75 * i5};
    if (f == 1) return {1.25 * i1, 0.0, -7.5 * i3, 10.0 * k * i4, -3.75 * i5, 0.0};
    return {0.0, -15.0 * i3, 30.0 * k * i4, -15.0 * i5, 0.0, 0.0};
  }
};

}  // namespace sift::cg
