#pragma once
// Truncated Gaussian kernel in one dimension: standard deviation w, cut off at c = 3w and
// renormalised over the truncated support so that int l du = 1 exactly:
//   l(u) = exp(-u^2 / (2 w^2)) / (sqrt(2 pi) w erf(3/sqrt 2))   for |u| < c, 0 otherwise,
//   L(u) = 1/2 + erf(u / (sqrt 2 w)) / (2 erf(3/sqrt 2)),  0 below -c, 1 above c.
// l jumps by about 1% of its peak at the cutoff; its derivative here is the classical one inside
// the support (the two delta functions at +-c are not represented), so pointwise balances that
// need dl/du (mass balance) hold only for points whose support does not cross a grid node's
// cutoff. The contact-stress balance uses kernel values only and holds for every kernel.
#include <cmath>

namespace sift::cg {

struct GaussKernel {
  static constexpr const char* name = "gauss";  // as the case file and /cg/kernel spell it
  double w;
  double c;
  double inv_w;
  double norm;       // 1 / (sqrt(2 pi) w erf(3/sqrt 2))
  double half_norm;  // 1 / (2 erf(3/sqrt 2))

  explicit GaussKernel(double width)
      : w(width),
        c(3.0 * width),
        inv_w(1.0 / width),
        norm(1.0 / (std::sqrt(2.0 * M_PI) * width * std::erf(3.0 / std::sqrt(2.0)))),
        half_norm(0.5 / std::erf(3.0 / std::sqrt(2.0))) {}

  double cutoff() const { return c; }

  double value(double u) const {
    const double x = u * inv_w;
    return std::abs(u) < c ? norm * std::exp(-0.5 * x * x) : 0.0;
  }

  double derivative(double u) const { return -u * inv_w * inv_w * value(u); }

  double antiderivative(double u) const {
    const double l = 0.5 + half_norm * std::erf(u * inv_w * M_SQRT1_2);
    return u >= c ? 1.0 : (u <= -c ? 0.0 : l);
  }
};

}  // namespace sift::cg
