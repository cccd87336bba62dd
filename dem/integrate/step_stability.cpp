#include "sift/dem/integrate/step_stability.hpp"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace sift::dem {

double step_amplification(double w_dt, double g_dt) {
  // A mode past any representable step (a ratio like 1e308) is unstable, not NaN.
  if (!std::isfinite(w_dt * w_dt) || !std::isfinite(g_dt)) return HUGE_VAL;
  const double w2 = w_dt * w_dt, g = g_dt;
  // Rows: the new x, v, a from the old (x, v, a), dt = 1 (see the header).
  Eigen::Matrix3d m;
  const Eigen::RowVector3d vh(0.0, 1.0, 0.5);
  const Eigen::RowVector3d x1 = Eigen::RowVector3d(1.0, 0.0, 0.0) + vh;
  const Eigen::RowVector3d a1 = -w2 * x1 - g * vh;
  m.row(0) = x1;
  m.row(1) = vh + 0.5 * a1;
  m.row(2) = a1;
  const double r = m.eigenvalues().cwiseAbs().maxCoeff();
  return std::isnan(r) ? HUGE_VAL : r;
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

// The largest radius over the modes s (w^2, g) with s in (0, packing_mode_factor]: collective
// modes share the contact's ratio g/w^2, so they lie on this ray. The radius is not monotone
// along it, so it is sampled.
double worst_radius(ContactMode c, double dt) {
  constexpr int samples = 96;
  double worst = 0.0;
  for (int k = 1; k <= samples; ++k) {
    const double s = packing_mode_factor * k / samples;
    worst = std::max(worst, step_amplification(std::sqrt(s * c.w2) * dt, s * c.g * dt));
  }
  return worst;
}

// Round-off in the eigenvalues of an undamped mode (radius exactly 1).
constexpr double radius_tolerance = 1e-9;

}  // namespace

StepStability packing_step_stability(const DemParams& p) {
  StepStability out;
  if (!(p.contact_time > 0.0 && p.restitution > 0.0 && p.restitution <= 1.0 && p.time_step > 0.0))
    return out;  // other rules refuse these
  const bool tangential = p.friction > 0.0 && p.tangential_stiffness_ratio + p.tangential_damping_ratio > 0.0;
  auto check = [&](double dt, const char** part, double* radius) {
    const double rn = worst_radius(normal_mode(p), dt);
    const double rt = tangential ? worst_radius(tangential_mode(p), dt) : 0.0;
    if (part) *part = rt > rn ? "tangential" : "normal";
    if (radius) *radius = std::max(rn, rt);
    return std::max(rn, rt) <= 1.0 + radius_tolerance;
  };
  out.stable = check(p.time_step, &out.part, &out.radius);
  if (!std::isfinite(out.radius)) out.stable = false;
  // The largest stable dt/t_c, by bisection between a stable and an unstable step (for these
  // modes stability holds from dt = 0 up to one limit).
  double lo = 0.0, hi = 2.0;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (check(mid * p.contact_time, nullptr, nullptr) ? lo : hi) = mid;
  }
  out.max_step_fraction = lo;
  return out;
}

}  // namespace sift::dem
