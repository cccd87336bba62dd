// The binary collision at the time steps of the time-step study (docs/verification.md, "the
// time step"): how far velocity Verlet's linear spring-dashpot contact lasts from t_c and rebounds
// from r_c at dt = t_c/N. The errors depend on dt/t_c only (the law is linear), so one table
// serves every case; the engine is sift's own, on a two-particle scene with no gravity.
//
//   collision_time_step
//
// Prints `collision_time_step N=... pair=... duration=... restitution=...` lines and a table.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "sift/dem/engine.hpp"

using namespace sift::dem;
using sift::small;

namespace {

struct Result {
  double duration, restitution;
};

// Particle 0 onto partner 1 (small-small, flowing) or onto the floor wall, head on at speed 1.
Result collide(int n_per_tc, bool wall, double phase) {
  DemParams p;
  p.contact_time = 0.02;
  p.restitution = 0.6;
  p.friction = 0.8;
  p.time_step = p.contact_time / n_per_tc;
  p.size_ratio = 1.5;
  Scene s;
  s.length = s.width = 20.0;
  s.gravity = Eigen::Vector3d(0, 0, -1e-300);
  s.floor_wall = wall;
    // The first touch falls at `phase` of a time step: the errors depend on it at large dt.
  const double z0 = wall ? 0.0 : 5.0, reach = wall ? 0.5 : 1.0;
  const double gap = (1.0 + phase) * p.time_step;
  auto add = [&](Eigen::Vector3d x, Eigen::Vector3d v) {
    s.position.push_back(x), s.velocity.push_back(v), s.omega.emplace_back(0, 0, 0);
    s.species.push_back(small);
  };
  add({10, 10, z0 + reach + gap}, {0, 0, -1.0});
  if (!wall) add({10, 10, z0}, {0, 0, 0});
  Engine e(p, s);
  auto overlap = [&] {
    const auto x = e.positions();
    return reach - (wall ? x[0].z() : (x[0] - x[1]).norm());
  };
  auto vrel = [&] {
    const auto v = e.velocities();
    return wall ? v[0].z() : v[0].z() - v[1].z();
  };
  const double before = vrel();
  double t_in = -1, t_out = -1, prev = overlap(), t_prev = e.time();
  for (int k = 0; k < 100000 && t_out < 0; ++k) {
    e.step();
    const double d = overlap();
    if (prev <= 0 && d > 0) t_in = t_prev + (e.time() - t_prev) * (-prev) / (d - prev);
    if (prev > 0 && d <= 0) t_out = t_prev + (e.time() - t_prev) * prev / (prev - d);
    prev = d, t_prev = e.time();
  }
  e.advance(5);
  return {(t_out - t_in) / p.contact_time, -vrel() / before / p.restitution};
}

}  // namespace

int main() {
  // Over 20 phases of the first touch within a step: the mean and the range of each ratio.
  fmt::print("| dt | pair | duration / t_c (mean, range) | restitution / r_c (mean, range) |\n"
             "|---|---|---|---|\n");
  constexpr int phases = 20;
  for (int n : {50, 35, 25, 15}) {
    for (bool wall : {false, true}) {
      double d_sum = 0, d_lo = 1e9, d_hi = -1e9, e_sum = 0, e_lo = 1e9, e_hi = -1e9;
      for (int k = 0; k < phases; ++k) {
        const Result r = collide(n, wall, (k + 0.5) / phases);
        d_sum += r.duration, e_sum += r.restitution;
        d_lo = std::min(d_lo, r.duration), d_hi = std::max(d_hi, r.duration);
        e_lo = std::min(e_lo, r.restitution), e_hi = std::max(e_hi, r.restitution);
      }
      const char* pair = wall ? "small-wall" : "small-small";
      fmt::print(stderr, "collision_time_step N={} pair={} duration={:.6f} restitution={:.6f}\n", n,
                 pair, d_sum / phases, e_sum / phases);
      fmt::print("| t_c/{} | {} | {:.4f} [{:.4f}, {:.4f}] | {:.4f} [{:.4f}, {:.4f}] |\n", n, pair,
                 d_sum / phases, d_lo, d_hi, e_sum / phases, e_lo, e_hi);
    }
  }
}
