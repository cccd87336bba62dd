#include "sift/continuum/exact/cole_hopf.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sift::continuum::exact {

namespace {
constexpr double pi = std::numbers::pi;

// b_n scaled by e^{-m}, m = max(a, 0), so that (1 - (-1)^n e^a) cannot overflow.
double scaled_b(int n, double Pe, double phi0, double k, double a, double m) {
  const double npi = n * pi;
  const double sign = (n % 2 == 0) ? 1.0 : -1.0;
  return 2.0 * npi * (std::exp(-m) - sign * std::exp(a - m)) * Pe * Pe * phi0 * (1.0 - phi0) /
         ((a * a + npi * npi) * (k * k + npi * npi));
}
}  // namespace

ColeHopf::ColeHopf(double peclet, double phi0_small) : Pe_(peclet), phi0_(phi0_small) {
  if (!(peclet > 0.0)) throw std::invalid_argument("Cole-Hopf solution D: Pe must be > 0");
  if (!(phi0_small >= 0.0 && phi0_small <= 1.0))
    throw std::invalid_argument("Cole-Hopf solution D: mean fraction must lie in [0, 1]");
  trivial_ = phi0_small == 0.0 || phi0_small == 1.0;
  k_ = 0.5 * Pe_;
  a_ = Pe_ * (0.5 - phi0_);
  m_ = std::max(a_, 0.0);
  one_minus_e2k_ = -std::expm1(-2.0 * k_);
  // |b_n| peaks at small n; scanning the first modes bounds it well enough for scaling.
  for (int n = 1; n <= 64; ++n)
    log_b_max_ = std::max(log_b_max_, std::log(std::abs(scaled_b(n, Pe_, phi0_, k_, a_, m_)) + 1e-300));
}

double ColeHopf::first_accurate_time(double peclet) {
  return 40.0 * peclet / (pi * pi * static_cast<double>(max_modes) * max_modes);
}

int ColeHopf::modes(double t) const {
  if (t <= 0.0) return max_modes;
  const double n = std::sqrt(40.0 * Pe_ / (pi * pi * t));
  return static_cast<int>(std::clamp(std::ceil(n), 64.0, static_cast<double>(max_modes)));
}

void ColeHopf::weights(double t, std::vector<double>& w) const {
  const int N = modes(t);
  w.resize(N);
  for (int n = 1; n <= N; ++n) {
    // lambda_n - lambda_1 = (n^2 - 1) pi^2 / Pe >= 0: no overflow.
    w[n - 1] = scaled_b(n, Pe_, phi0_, k_, a_, m_) * std::exp(-(static_cast<double>(n) * n - 1.0) * pi * pi / Pe_ * t);
  }
}

ColeHopf::LogPsi ColeHopf::evaluate(double z, double t, const std::vector<double>& w) const {
  const double lambda_1 = pi * pi / Pe_ + 0.25 * Pe_;
  // Exponents of the two steady terms (both <= 0 after scaling by e^{-m}).
  const double e1 = -k_ * z - m_;
  const double e2 = a_ - m_ + k_ * (z - 1.0);
  const double series_log = log_b_max_ - lambda_1 * t;
  const double S = std::max({e1, e2, series_log});
  const double t1 = std::exp(e1 - S), t2 = std::exp(e2 - S);
  const double g1 = -std::expm1(-2.0 * k_ * (1.0 - z));  // 1 - e^{-2k(1-z)}
  const double g2 = -std::expm1(-2.0 * k_ * z);          // 1 - e^{-2kz}
  double psi = (t1 * g1 + t2 * g2) / one_minus_e2k_;
  double psi_z = k_ * (-t1 * (2.0 - g1) + t2 * (2.0 - g2)) / one_minus_e2k_;
  const double series_scale = std::exp(-lambda_1 * t - S);  // <= 1 / max|b_n|
  if (series_scale > 0.0) {
    // sin(n pi z), cos(n pi z) by the angle-addition recurrence: one sin/cos pair per point.
    const double s1 = std::sin(pi * z), c1 = std::cos(pi * z);
    double sn = s1, cn = c1;
    double sum = 0.0, sum_z = 0.0;
    for (std::size_t n = 1; n <= w.size(); ++n) {
      sum += w[n - 1] * sn;
      sum_z += w[n - 1] * static_cast<double>(n) * pi * cn;
      const double s_next = sn * c1 + cn * s1;
      cn = cn * c1 - sn * s1;
      sn = s_next;
    }
    psi += series_scale * sum;
    psi_z += series_scale * sum_z;
  }
  return {S + std::log(psi), psi_z / psi};
}

double ColeHopf::phi_large(double z, double t) const {
  if (trivial_ || t <= 0.0) return 1.0 - phi0_;
  std::vector<double> w;
  weights(t, w);
  return 0.5 + evaluate(z, t, w).ratio / Pe_;
}

double ColeHopf::average_large(double a, double b, double t) const {
  if (trivial_ || t <= 0.0) return 1.0 - phi0_;
  std::vector<double> w;
  weights(t, w);
  // The integral of phi^l = 1/2 + psi_z/(Pe psi) over [a, b].
  return 0.5 + (evaluate(b, t, w).log_psi - evaluate(a, t, w).log_psi) / (Pe_ * (b - a));
}

std::vector<double> ColeHopf::cell_averages_large(int cells, double t) const {
  std::vector<double> out(cells, 1.0 - phi0_);
  if (trivial_ || t <= 0.0) return out;
  std::vector<double> w;
  weights(t, w);
  double log_below = evaluate(0.0, t, w).log_psi;
  for (int i = 0; i < cells; ++i) {
    const double z1 = static_cast<double>(i + 1) / cells;
    const double log_above = evaluate(z1, t, w).log_psi;
    out[i] = 0.5 + (log_above - log_below) * cells / Pe_;
    log_below = log_above;
  }
  return out;
}

}  // namespace sift::continuum::exact
