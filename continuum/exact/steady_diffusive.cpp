#include "sift/continuum/exact/steady_diffusive.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sift::continuum::exact {

double logistic(double x) {
  if (x >= 0.0) return 1.0 / (1.0 + std::exp(-x));
  const double e = std::exp(x);
  return e / (1.0 + e);
}

double softplus(double x) { return std::max(x, 0.0) + std::log1p(std::exp(-std::abs(x))); }

namespace {

// ln(e^x - 1) for x > 0.
double log_expm1(double x) { return x > 30.0 ? x + std::log1p(-std::exp(-x)) : std::log(std::expm1(x)); }

}  // namespace

SteadyDiffusive::SteadyDiffusive(double peclet, double phi0_small) : Pe_(peclet) {
  if (!(peclet >= 0.0)) throw std::invalid_argument("steady solution C: Pe must be >= 0");
  if (!(phi0_small >= 0.0 && phi0_small <= 1.0))
    throw std::invalid_argument("steady solution C: mean fraction must lie in [0, 1]");
  if (phi0_small == 0.0 || phi0_small == 1.0 || peclet == 0.0) {
    constant_ = 1.0 - phi0_small;
    log_c_ = 0.0;
    return;
  }
  const double log_A = std::log(-std::expm1(-phi0_small * peclet));  // ln(1 - e^{-phi0 Pe})
  const double log_E = log_expm1((1.0 - phi0_small) * peclet);      // ln(e^{(1-phi0)Pe} - 1)
  log_c_ = log_E - log_A - peclet;
}

double SteadyDiffusive::phi_large(double z) const {
  if (constant_ >= 0.0) return constant_;
  return logistic(log_c_ + Pe_ * z);
}

double SteadyDiffusive::average_large(double a, double b) const {
  if (constant_ >= 0.0) return constant_;
  const double d = Pe_ * (b - a);
  const double x_a = log_c_ + Pe_ * a;
  // softplus(x_a + d) - softplus(x_a) = log1p(logistic(x_a) expm1(d)): no cancellation for thin
  // cells; for thick ones the plain difference is exact enough and expm1 would overflow.
  if (d < 30.0) return std::log1p(logistic(x_a) * std::expm1(d)) / d;
  return std::clamp((softplus(x_a + d) - softplus(x_a)) / d, 0.0, 1.0);
}

}  // namespace sift::continuum::exact
