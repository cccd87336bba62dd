// Engine::settle: the settling phase before t = 0 (see engine.hpp). A loose random packing at
// 30% solid fraction stands about twice as high as the flow it becomes; falling that far, the top
// particles land at 5-6 sqrt(g d_s), which soft contacts (the paper's t_c = 4e-4 s) answer with
// overlaps of 10% of d_s and more. Capping every speed at max_speed while the packing settles
// under the normal component of gravity bounds every approach speed, so landings are gentle
// whatever the contact stiffness; the run proper then starts from rest on a settled bed.
#include "sift/dem/engine.hpp"

#include <algorithm>
#include <cmath>

namespace sift::dem {

namespace {

// Scales v (and the surface speed a |w|) of the flowing particles down to at most cap; returns
// the rms speed found before capping.
double cap_speeds(Particles& p, double cap) {
  double sum2 = 0.0;
  for (int i = 0; i < p.n_flow; ++i) {
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    const double w2 = (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]) * p.radius[i] *
                      p.radius[i];
    const double v = std::sqrt(v2), s = std::sqrt(w2);
    sum2 += v2;
    if (v > cap) {
      const double f = cap / v;
      p.vx[i] *= f, p.vy[i] *= f, p.vz[i] *= f;
    }
    if (s > cap) {
      const double f = cap / s;
      p.wx[i] *= f, p.wy[i] *= f, p.wz[i] *= f;
    }
  }
  return p.n_flow > 0 ? std::sqrt(sum2 / p.n_flow) : 0.0;
}

}  // namespace

SettleResult Engine::settle(const SettleOptions& o) {
  SettleResult r;
  const Eigen::Vector3d tilted = gravity_;
  gravity_ = Eigen::Vector3d(0.0, 0.0, tilted.z());
  const double cap = o.max_speed;
  // Capping every 10 steps: between caps a particle gains at most 10 dt g, a thousandth of the
  // cap at dt = t_c/50 for the stiffest contacts allowed.
  const long long chunk = 10;
  const long long max_steps = std::max<long long>(chunk, std::llround(o.max_time / dt_));
  double rest_since = -1.0;
  reset_peak_overlap();
  while (r.steps < max_steps) {
    advance(chunk);
    r.steps += chunk;
    const double rms = cap_speeds(p_, cap);
    r.final_rms_speed = rms;
    const double t = static_cast<double>(r.steps) * dt_;
    if (rms < o.rest_speed) {
      if (rest_since < 0.0) rest_since = t;
      if (t - rest_since >= o.rest_time) {
        r.converged = true;
        break;
      }
    } else {
      rest_since = -1.0;
    }
  }
  r.time = static_cast<double>(r.steps) * dt_;
  r.peak_overlap = watch_.peak;

  // t = 0: at rest, under the run's gravity, forces recomputed for the resting state (the first
  // half kick uses them).
  gravity_ = tilted;
  for (int i = 0; i < p_.n_flow; ++i) p_.vx[i] = p_.vy[i] = p_.vz[i] = p_.wx[i] = p_.wy[i] = p_.wz[i] = 0.0;
  step_ = 0;
  t_ = 0.0;
  rebuild();  // the list and its reference flow (now at rest) start at step 0
  compute_forces<true>();
  watch_.clear();
  unwrap_potential_ = 0.0;
  energy_ref_valid_ = false;
  return r;
}

}  // namespace sift::dem
