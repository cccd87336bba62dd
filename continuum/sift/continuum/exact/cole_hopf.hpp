#pragma once
// D. Time-dependent solution with diffusion from a homogeneous start (Cole-Hopf), scaled
// variables, Pe = q h / D > 0, phi0 the mean SMALL fraction (reference/segregation-exact.md):
//   phi^s = 1/2 - psi_z / (Pe psi),  psi = psi_s(z) + sum_n b_n sin(n pi z) e^{-lambda_n t}.
// Stable for large Pe: psi_s = [sinh(k(1-z)) + e^a sinh(kz)] / sinh k is written with decaying
// exponentials only, and psi is carried as e^{-S(z,t)} psi with S the log of its largest term,
// so nothing overflows or underflows (valid far beyond the Pe = 300 of the reference).
// Cell averages are exact: the integral of phi^s is z/2 - ln(psi)/Pe.
#include <vector>

namespace sift::continuum::exact {

class ColeHopf {
 public:
  ColeHopf(double peclet, double phi0_small);
  double phi_large(double z, double t) const;
  double average_large(double a, double b, double t) const;  // a < b
  std::vector<double> cell_averages_large(int cells, double t) const;  // over [0, 1]

  // Modes kept at time t: the first N with n^2 pi^2 t / Pe <= 40 (at least 64, at most
  // max_modes).
  int modes(double t) const;
  static constexpr int max_modes = 200000;
  // The earliest (scaled) time at which max_modes reach that accuracy: 40 Pe / (pi N)^2.
  // Before it the series is cut short and its values are not the solution.
  static double first_accurate_time(double peclet);

 private:
  struct LogPsi {
    double log_psi;  // ln psi (up to a z-independent constant)
    double ratio;    // psi_z / psi
  };
  // weights[n-1] = b_n e^{-(lambda_n - lambda_1) t}; scale = -lambda_1 t.
  void weights(double t, std::vector<double>& w) const;
  LogPsi evaluate(double z, double t, const std::vector<double>& w) const;

  double Pe_, phi0_, k_, a_, m_, one_minus_e2k_;
  double log_b_max_ = -1e300;  // ln max_n |b_n| (scaled by e^{-m})
  bool trivial_ = false;       // phi0 = 0 or 1: nothing moves
};

}  // namespace sift::continuum::exact
