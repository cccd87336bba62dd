#pragma once
// The settled paper chute the DEM benchmarks share (bench/dem_throughput, bench/dem_vs_lammps):
// the seed paper's scene (5000 + 1481 particles, d_l/d_s = 1.5, 83.3 x 5, 25 degrees) with the
// stiff t_c = 0.005 and dt = 1e-4, settled by letting the loose packing fall and flow.
#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "sift/dem/engine.hpp"

namespace sift::bench {

inline dem::DemParams paper_params() {
  dem::DemParams p;
  p.n_small = 5000;
  p.n_large = 1481;
  p.size_ratio = 1.5;
  p.length = 83.3;
  p.width = 5.0;
  p.angle_deg = 25.0;
  p.contact_time = 0.005;
  p.restitution = 0.6;
  p.friction = 0.8;
  p.time_step = 1e-4;
  p.skin = 0.2;
  p.seed = 1;
  p.fill_fraction = 0.35;
  // As dense as random sequential addition gets in practice (287 base particles on 83.3 x 5;
  // the LIGGGHTS reference scene had 291).
  p.base_coverage = 1.0;
  return p;
}

// The paper scene after `settle_time` of flow from its loose packing. A larger step (t_c/12,
// within the t_c/10 bound) makes this cheap; the measurements then use the case's dt.
inline std::unique_ptr<dem::Engine> settled_paper_chute(double settle_time) {
  dem::DemParams settle = paper_params();
  settle.time_step = settle.contact_time / 12.0;
  settle.threads = 2;
  const auto t0 = std::chrono::steady_clock::now();
  auto e = std::make_unique<dem::Engine>(settle);
  e->advance(static_cast<long long>(settle_time / settle.time_step));
  fmt::print("# settled the paper scene for t = {} in {:.1f} s ({} particles)\n", settle_time,
             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
             e->n_particles());
  return e;
}

// The engine's state as a Scene, copied `copies` times along x (ids reassembled small, large,
// base). Springs are not carried: the copy starts with fresh contacts.
inline dem::Scene replicate(const dem::Engine& e, int copies) {
  dem::Scene s;
  s.length = e.length() * copies;
  s.width = e.width();
  s.gravity = e.gravity();
  s.floor_wall = true;
  const auto x = e.positions(), v = e.velocities(), w = e.angular_velocities();
  const auto sp = e.species();
  for (int species : {0, 1, 2})
    for (int c = 0; c < copies; ++c)
      for (std::size_t k = 0; k < x.size(); ++k) {
        if (sp[k] != species) continue;
        Eigen::Vector3d xc = x[k];
        xc.x() = xc.x() - e.length() * std::floor(xc.x() / e.length()) + c * e.length();
        s.position.push_back(xc);
        s.velocity.push_back(v[k]);
        s.omega.push_back(w[k]);
        s.species.push_back(species);
      }
  return s;
}

}  // namespace sift::bench
