#include "sift/dem/integrate/step_stability.hpp"

#include <algorithm>
#include <cmath>

namespace sift::dem {

double step_amplification(double w_dt, double g_dt) {
  const double W = w_dt * w_dt, G = g_dt;
  // A mode past any representable step (a ratio like 1e308) is unstable, not NaN.
  if (!std::isfinite(W) || !std::isfinite(G)) return HUGE_VAL;
  // Eigenvalues of the 2x2 map of the header: lambda^2 - T lambda + D = 0.
  const double T = 2.0 - W - G, D = 1.0 - G, disc = T * T - 4.0 * D;
  if (disc < 0.0) return std::sqrt(D);  // a complex pair, |lambda|^2 = D (> T^2/4 >= 0)
  const double r = std::sqrt(disc);
  return std::max(std::abs(0.5 * (T + r)), std::abs(0.5 * (T - r)));
}

double stable_step_limit(double w, double g) {
  // (w dt)^2 + 2 g dt - 4 = 0, its positive root rationalised (no cancellation for w -> 0).
  return 4.0 / (g + std::sqrt(g * g + 4.0 * w * w));
}

namespace {

// A contact's mode per unit m_ij at restitution r_c and contact time t_c (LinearSpringDashpot).
struct ContactMode {
  double w2 = 0.0, g = 0.0;
};

ContactMode normal_mode(const DemParams& p) {
  const double lr = std::log(p.restitution), tc = p.contact_time;
  return {(M_PI * M_PI + lr * lr) / (tc * tc), -2.0 * lr / tc};
}

ContactMode tangential_mode(const DemParams& p) {
  const ContactMode n = normal_mode(p);
  return {3.5 * p.tangential_stiffness_ratio * n.w2, 3.5 * p.tangential_damping_ratio * n.g};
}

}  // namespace

StepStability packing_step_stability(const DemParams& p) {
  StepStability out;
  if (!(p.contact_time > 0.0 && p.restitution > 0.0 && p.restitution <= 1.0 && p.time_step > 0.0))
    return out;  // other rules refuse these
  const bool tangential =
      p.friction > 0.0 && p.tangential_stiffness_ratio + p.tangential_damping_ratio > 0.0;
  // Collective modes share the contact's ratio g/w^2 and reach packing_mode_factor times its
  // (w^2, g); W + 2G grows along that ray, so the stiffest of them decides.
  const double s = packing_mode_factor, dt = p.time_step;
  double limit = HUGE_VAL;
  auto part = [&](ContactMode m, const char* name) {
    const double w = std::sqrt(s * m.w2), g = s * m.g;
    const double lim = stable_step_limit(w, g);
    if (!(lim >= limit)) {  // the tighter part names the fault (NaN: a ratio past any step)
      limit = lim;
      out.part = name;
      out.radius = step_amplification(w * dt, g * dt);
    }
  };
  part(normal_mode(p), "normal");
  if (tangential) part(tangential_mode(p), "tangential");
  out.max_step_fraction = std::isfinite(limit) ? limit / p.contact_time : 0.0;
  out.stable = dt <= limit * (1.0 + 1e-12);  // round-off of a step given as a fraction of t_c
  return out;
}

}  // namespace sift::dem
