#pragma once
// Heaviside (top-hat) kernel in one dimension: half-width c = w,
//   l(u) = 1/(2c) for |u| < c, 0 otherwise;   L(u) = clamp((u + c)/(2c), 0, 1).
// Its derivative is zero inside and outside the support (the delta functions at +-c are not
// represented): fields are piecewise constant in the particle positions. The contact-stress balance
// -d sigma/dz = sum f (l(z - c_ij) - l(z - z_i)) uses kernel values only and still holds exactly.
#include <algorithm>

namespace sift::cg {

struct HeavisideKernel {
  static constexpr const char* name = "heaviside";  // as the case file and /cg/kernel spell it
  double c;
  double inv_2c;

  explicit HeavisideKernel(double width) : c(width), inv_2c(0.5 / width) {}

  double cutoff() const { return c; }
  double value(double u) const { return (u > -c && u < c) ? inv_2c : 0.0; }
  double derivative(double) const { return 0.0; }
  double antiderivative(double u) const { return std::clamp((u + c) * inv_2c, 0.0, 1.0); }
};

}  // namespace sift::cg
