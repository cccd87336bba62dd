#include "sift/fit/segregation_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sift::fit {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Cumulative pressure from the top, P_k = int_{z_k}^{top} rho dz (trapezoid; g cos theta drops
// out of the thresholds).
std::vector<double> cumulative_from_top(std::span<const double> z, std::span<const double> rho) {
  const std::size_t n = z.size();
  std::vector<double> P(n, 0.0);
  for (std::size_t k = n - 1; k-- > 0;) P[k] = P[k + 1] + 0.5 * (rho[k] + rho[k + 1]) * (z[k + 1] - z[k]);
  return P;
}

// Height where the decreasing P crosses `level`, by linear interpolation.
double crossing(std::span<const double> z, const std::vector<double>& P, double level) {
  for (std::size_t k = 0; k + 1 < z.size(); ++k) {
    if (P[k] >= level && P[k + 1] < level) {
      const double s = (P[k] - level) / (P[k] - P[k + 1]);
      return z[k] + s * (z[k + 1] - z[k]);
    }
  }
  return level > 0.5 * P.front() ? z.front() : z.back();
}

struct Node {
  double z, phi_l, phi_s, f_l, f_kin_l, sigma_zz, rho, rho_s, rho_l, w, w_s, w_l, u, beta_s, beta_l;
};

// Integrals over [z_b, z_s] use the nodes inside it (trapezoid), which is all the precision the
// CG width leaves.
std::vector<Node> flow_nodes(const cg::CgFields& f, const FlowDepth& d) {
  std::vector<Node> out;
  const auto& mix = f.mixture;
  const auto& s = f.part[0];
  const auto& l = f.part[1];
  for (std::size_t k = 0; k < f.nz(); ++k) {
    if (f.z[k] < d.z_b || f.z[k] > d.z_s || !(mix.rho[k] > 0)) continue;
    Node n{};
    n.z = f.z[k];
    n.rho = mix.rho[k];
    n.rho_s = s.rho[k];
    n.rho_l = l.rho[k];
    n.phi_l = n.rho_l / n.rho;
    n.phi_s = n.rho_s / n.rho;
    n.sigma_zz = mix.stress[9 * k + 8];
    n.f_l = n.sigma_zz != 0 ? l.stress[9 * k + 8] / n.sigma_zz : nan;
    const double kin = s.kinetic_stress[9 * k + 8] + l.kinetic_stress[9 * k + 8];
    n.f_kin_l = kin != 0 ? l.kinetic_stress[9 * k + 8] / kin : nan;
    n.w = mix.velocity[3 * k + 2];
    n.u = mix.velocity[3 * k + 0];
    n.w_s = s.velocity[3 * k + 2];
    n.w_l = l.velocity[3 * k + 2];
    n.beta_s = s.beta[3 * k + 2];
    n.beta_l = l.beta[3 * k + 2];
    out.push_back(n);
  }
  return out;
}

template <class G>
double trapz(const std::vector<Node>& n, G g) {
  double sum = 0;
  for (std::size_t k = 0; k + 1 < n.size(); ++k) sum += 0.5 * (g(n[k]) + g(n[k + 1])) * (n[k + 1].z - n[k].z);
  return sum;
}

// int y dphi^l along the profile (phi-space integral of eq. 15).
template <class G>
double phi_integral(const std::vector<Node>& n, G y) {
  double sum = 0;
  for (std::size_t k = 0; k + 1 < n.size(); ++k)
    sum += 0.5 * (y(n[k]) + y(n[k + 1])) * (n[k + 1].phi_l - n[k].phi_l);
  return sum;
}

// Least squares slope through the origin of y against x.
template <class X, class Y>
double slope_through_origin(const std::vector<Node>& n, X x, Y y) {
  double sxy = 0, sxx = 0;
  for (const auto& e : n) {
    const double xv = x(e), yv = y(e);
    if (!std::isfinite(xv) || !std::isfinite(yv)) continue;
    sxy += xv * yv;
    sxx += xv * xv;
  }
  return sxx > 0 ? sxy / sxx : nan;
}

}  // namespace

FlowDepth flow_depth(std::span<const double> z, std::span<const double> rho, double kappa) {
  FlowDepth d;
  if (z.size() < 2) return d;
  const auto P = cumulative_from_top(z, rho);
  d.z_b = crossing(z, P, (1 - kappa) * P.front());
  d.z_s = crossing(z, P, kappa * P.front());
  return d;
}

SegregationFit fit_fields(const cg::CgFields& f, double g_normal, double kappa) {
  SegregationFit r;
  r.depth = flow_depth(f.z, f.mixture.rho, kappa);
  auto n = flow_nodes(f, r.depth);
  if (n.size() < 3) {
    r.B = r.B_ls = r.B_kin = r.B_kin_ls = r.c_s = r.c_l = r.q = r.q_ls = nan;
    return r;
  }
  const double mass = trapz(n, [](const Node& e) { return e.rho; });
  const double mass_l = trapz(n, [](const Node& e) { return e.rho_l; });
  const double mass_s = trapz(n, [](const Node& e) { return e.rho_s; });
  r.phi_l_mean = mass_l / mass;
  double lo = 1, hi = 0;
  for (const auto& e : n) {
    lo = std::min(lo, e.phi_l);
    hi = std::max(hi, e.phi_l);
  }
  r.phi_l_range = hi - lo;

  auto seg = [](const Node& e) { return e.phi_s * e.phi_l; };
  auto excess = [](const Node& e) { return e.f_l - e.phi_l; };
  auto excess_kin = [](const Node& e) { return e.f_kin_l - e.phi_l; };
  const double den = phi_integral(n, seg);
  r.B_num = phi_integral(n, excess);
  r.B_den = den;
  r.B = den != 0 ? r.B_num / den : nan;
  r.B_kin = den != 0 ? phi_integral(n, excess_kin) / den : nan;
  r.B_ls = slope_through_origin(n, seg, excess);
  r.B_kin_ls = slope_through_origin(n, seg, excess_kin);

  // df^v/dz by central differences inside the flow (one-sided at its ends).
  const std::size_t m = n.size();
  std::vector<double> dfl(m);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 == m ? m - 1 : k + 1;
    dfl[k] = (n[b].f_l - n[a].f_l) / (n[b].z - n[a].z);
  }
  double num_l = 0, num_s = 0;
  for (std::size_t k = 0; k + 1 < m; ++k) {
    const double dz = n[k + 1].z - n[k].z;
    num_l += 0.5 * dz * ((n[k].sigma_zz * dfl[k] - n[k].beta_l) + (n[k + 1].sigma_zz * dfl[k + 1] - n[k + 1].beta_l));
    // f^s = 1 - f^l, so df^s/dz = -df^l/dz
    num_s += 0.5 * dz * ((-n[k].sigma_zz * dfl[k] - n[k].beta_s) + (-n[k + 1].sigma_zz * dfl[k + 1] - n[k + 1].beta_s));
  }
  const double den_l = trapz(n, [](const Node& e) { return e.rho_l * (e.w_l - e.w); });
  const double den_s = trapz(n, [](const Node& e) { return e.rho_s * (e.w_s - e.w); });
  r.c_num = num_l;
  r.c_den = den_l;
  r.c_l = den_l != 0 ? num_l / den_l : nan;
  r.c_s = den_s != 0 ? num_s / den_s : nan;
  r.q = r.B / r.c_l * g_normal;
  r.q_ls = r.B_ls / r.c_l * g_normal;

  const double w_mean = trapz(n, [](const Node& e) { return e.rho * e.w; }) / mass;
  const double w_l = mass_l > 0 ? trapz(n, [](const Node& e) { return e.rho_l * e.w_l; }) / mass_l : nan;
  r.w_rel = w_l - w_mean;
  r.phi_s_large = mass_l > 0 ? trapz(n, [](const Node& e) { return e.rho_l * e.phi_s; }) / mass_l : nan;
  r.u_mean = trapz(n, [](const Node& e) { return e.rho * e.u; }) / mass;
  const double zb = r.depth.z_b;
  r.com_l = mass_l > 0 ? trapz(n, [zb](const Node& e) { return e.rho_l * (e.z - zb); }) / mass_l : nan;
  r.com_s = mass_s > 0 ? trapz(n, [zb](const Node& e) { return e.rho_s * (e.z - zb); }) / mass_s : nan;
  return r;
}

WindowFit fit_window(double t0, double t1, long samples, const cg::CgFields& mean,
                     std::span<const cg::CgFields> blocks, double g_normal, double kappa) {
  WindowFit w;
  w.t0 = t0;
  w.t1 = t1;
  w.samples = samples;
  w.value = fit_fields(mean, g_normal, kappa);
  std::vector<SegregationFit> fits;
  for (const auto& b : blocks) fits.push_back(fit_fields(b, g_normal, kappa));
  const double nb = static_cast<double>(fits.size());
  // Standard error of the mean over the blocks of any scalar of the fit.
  auto se_of = [&](auto get) {
    if (fits.size() < 2) return nan;
    double mean_v = 0;
    for (const auto& f : fits) mean_v += get(f);
    mean_v /= nb;
    double ss = 0;
    for (const auto& f : fits) ss += (get(f) - mean_v) * (get(f) - mean_v);
    return std::sqrt(ss / (nb - 1) / nb);
  };
  for_each_scalar([&](const char*, auto member) {
    w.se.*member = se_of([member](const SegregationFit& f) { return f.*member; });
  });
  w.se.depth.z_b = se_of([](const SegregationFit& f) { return f.depth.z_b; });
  w.se.depth.z_s = se_of([](const SegregationFit& f) { return f.depth.z_s; });
  return w;
}

}  // namespace sift::fit
