#include "sift/coupling/pipeline/q_routes.hpp"

#include <gsl/gsl_fit.h>

#include <array>
#include <cmath>

namespace sift::coupling {

PooledQ pooled_q(const std::vector<const fit::SegregationFit*>& use, double g_normal) {
  PooledQ out;
  if (use.empty()) return out;
  // {B, c, q_eq9, q_wrel} pooled over all windows but `skip` (none skipped: skip = size).
  auto pooled = [&](std::size_t skip) {
    double bn = 0, bd = 0, cn = 0, cd = 0, w = 0, ps = 0;
    for (std::size_t k = 0; k < use.size(); ++k) {
      if (k == skip) continue;
      bn += use[k]->B_num;
      bd += use[k]->B_den;
      cn += use[k]->c_num;
      cd += use[k]->c_den;
      w += use[k]->w_rel;
      ps += use[k]->phi_s_large;
    }
    const double B = bn / bd, cc = cn / cd;
    return std::array<double, 4>{B, cc, B / cc * g_normal, w / ps};
  };
  const auto all = pooled(use.size());
  out.B = all[0];
  out.c = all[1];
  out.q_eq9 = all[2];
  out.q_wrel = all[3];
  if (use.size() < 3) return out;
  // Jackknife: se^2 = (m - 1)/m sum_k (x_(k) - mean x_(.))^2 over the leave-one-out estimates.
  const double m = static_cast<double>(use.size());
  std::vector<std::array<double, 4>> leave_one_out;
  for (std::size_t k = 0; k < use.size(); ++k) leave_one_out.push_back(pooled(k));
  auto jackknife = [&](int which) {
    double mean = 0;
    for (const auto& j : leave_one_out) mean += j[which];
    mean /= m;
    double ss = 0;
    for (const auto& j : leave_one_out) ss += (j[which] - mean) * (j[which] - mean);
    return std::sqrt((m - 1) / m * ss);
  };
  out.q_eq9_se = jackknife(2);
  out.q_wrel_se = jackknife(3);
  return out;
}

LineFit fit_line(const std::vector<double>& t, const std::vector<double>& z) {
  LineFit out;
  const std::size_t n = t.size();
  if (n < 2 || z.size() != n) return out;
  double c0 = 0, c1 = 0, cov00 = 0, cov01 = 0, cov11 = 0, sumsq = 0;
  if (gsl_fit_linear(t.data(), 1, z.data(), 1, n, &c0, &c1, &cov00, &cov01, &cov11, &sumsq) != 0)
    return out;
  out.slope = c1;
  if (n > 2) out.slope_se = std::sqrt(cov11);  // cov11 = (sumsq / (n - 2)) / sum (t - t_mean)^2
  return out;
}

}  // namespace sift::coupling
