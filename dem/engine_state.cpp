// Checkpoint support: Engine::save_state and Engine::restore_state.
#include "sift/dem/engine.hpp"
#include "sift/dem/neighbor/spring_store.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sift::dem {

State Engine::save_state() const {
  const std::size_t n = p_.size();
  const int nf = p_.n_flow;
  State s;
  s.t = t_;
  s.step = step_;
  s.rebuilds = rebuilds_;
  s.threads = threads_;
  for (auto* v : {&s.position, &s.velocity, &s.omega, &s.force, &s.torque}) v->resize(3 * n);
  s.reference_position.resize(3 * nf);
  s.wall_spring.resize(3 * nf);
  s.order.resize(nf);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t q = 3 * static_cast<std::size_t>(p_.id[k]);
    auto put = [&](std::vector<double>& out, double a, double b, double c) {
      out[q] = a, out[q + 1] = b, out[q + 2] = c;
    };
    put(s.position, p_.x[k], p_.y[k], p_.z[k]);
    put(s.velocity, p_.vx[k], p_.vy[k], p_.vz[k]);
    put(s.omega, p_.wx[k], p_.wy[k], p_.wz[k]);
    put(s.force, p_.fx[k], p_.fy[k], p_.fz[k]);
    put(s.torque, p_.tx[k], p_.ty[k], p_.tz[k]);
    if (static_cast<int>(k) < nf) {
      put(s.reference_position, xr_[k], yr_[k], zr_[k]);
      put(s.wall_spring, wxi_x_[k], wxi_y_[k], wxi_z_[k]);
      s.order[k] = p_.id[k];
    }
  }
  auto keep = [&](int i, int j, double x, double y, double z) {
    if (x == 0.0 && y == 0.0 && z == 0.0) return;
    s.spring_i.push_back(p_.id[i]);
    s.spring_j.push_back(p_.id[j]);
    s.spring.insert(s.spring.end(), {x, y, z});
  };
  for (int i = 0; i < nf; ++i) {
    for (int k = nl_.row[i]; k < nl_.row[i + 1]; ++k)
      keep(i, nl_.j[k], nl_.xi_x[k], nl_.xi_y[k], nl_.xi_z[k]);
    for (int k = nl_.base_row[i]; k < nl_.base_row[i + 1]; ++k)
      keep(i, nl_.base_j[k], nl_.bxi_x[k], nl_.bxi_y[k], nl_.bxi_z[k]);
  }
  s.flow_z = flow_.z;
  s.flow_vx = flow_.vx;
  s.flow_vy = flow_.vy;
  s.flow_step = flow_.bound.step;
  s.skin = skin_;
  s.rng = rng_.state();
  return s;
}

void Engine::restore_state(const State& s) {
  const std::size_t n = p_.size();
  const int nf = p_.n_flow;
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("dem::Engine::restore_state: " + what);
  };
  for (const auto* v : {&s.position, &s.velocity, &s.omega, &s.force, &s.torque})
    if (v->size() != 3 * n) fail("per-particle arrays must have 3 x " + std::to_string(n) + " values");
  if (s.reference_position.size() != 3 * static_cast<std::size_t>(nf) ||
      s.wall_spring.size() != 3 * static_cast<std::size_t>(nf) ||
      s.order.size() != static_cast<std::size_t>(nf))
    fail("flowing-particle arrays must match " + std::to_string(nf) + " flowing particles");
  if (s.spring_i.size() != s.spring_j.size() || s.spring.size() != 3 * s.spring_i.size())
    fail("spring arrays must have matching sizes");
  for (std::size_t m = 0; m < s.spring_i.size(); ++m)
    if (s.spring_i[m] < 0 || s.spring_i[m] >= static_cast<int>(n) || s.spring_j[m] < 0 ||
        s.spring_j[m] >= static_cast<int>(n))
      fail("spring ids out of range");
  {
    bool ok = s.flow_vx.size() == s.flow_z.size() && s.flow_vy.size() == s.flow_z.size() &&
              s.flow_step >= 0 && s.flow_step <= s.step;
    for (std::size_t k = 0; ok && k < s.flow_z.size(); ++k)
      ok = std::isfinite(s.flow_z[k]) && std::isfinite(s.flow_vx[k]) && std::isfinite(s.flow_vy[k]) &&
           (k == 0 || s.flow_z[k] > s.flow_z[k - 1]);
    if (!ok)
      fail("reference flow: finite nodes of matching sizes with strictly ascending z, built at a "
           "step in [0, step]");
  }
  if (!(s.skin == 0.0 || (s.skin > 0.0 && s.skin <= params_.skin)))
    fail("skin must be in (0, dem.skin = " + std::to_string(params_.skin) + "], or 0 (not stored)");
  {
    std::vector<char> seen(nf, 0);
    for (int id : s.order) {
      if (id < 0 || id >= nf || seen[id]) fail("order must be a permutation of the flowing ids");
      seen[id] = 1;
    }
  }

  // Flowing particles in the internal order of the last build; base particles keep theirs.
  std::vector<int> internal_of_id(n);
  for (std::size_t k = 0; k < n; ++k) internal_of_id[p_.id[k]] = static_cast<int>(k);
  std::vector<int> perm(nf);
  for (int k = 0; k < nf; ++k) perm[k] = internal_of_id[s.order[k]];
  p_.permute_prefix(perm);

  xr_.assign(n, 0.0);
  yr_.assign(n, 0.0);
  zr_.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t q = 3 * static_cast<std::size_t>(p_.id[k]);
    p_.x[k] = s.position[q], p_.y[k] = s.position[q + 1], p_.z[k] = s.position[q + 2];
    p_.vx[k] = s.velocity[q], p_.vy[k] = s.velocity[q + 1], p_.vz[k] = s.velocity[q + 2];
    p_.wx[k] = s.omega[q], p_.wy[k] = s.omega[q + 1], p_.wz[k] = s.omega[q + 2];
    if (static_cast<int>(k) < nf) {
      xr_[k] = s.reference_position[q];
      yr_[k] = s.reference_position[q + 1];
      zr_[k] = s.reference_position[q + 2];
      wxi_x_[k] = s.wall_spring[q];
      wxi_y_[k] = s.wall_spring[q + 1];
      wxi_z_[k] = s.wall_spring[q + 2];
    } else {
      xr_[k] = p_.x[k], yr_[k] = p_.y[k], zr_[k] = p_.z[k];
    }
  }
  // The same reference positions and flow in the same order give the same lists and the same
  // rebuild steps as the uninterrupted run.
  flow_.z = s.flow_z;
  flow_.vx = s.flow_vx;
  flow_.vy = s.flow_vy;
  flow_.bound.step = s.flow_step;
  // The stored skin where it adapts; a fixed one is dem.skin whatever the checkpoint's.
  set_skin(params_.adaptive_skin && s.skin > 0.0 ? s.skin : params_.skin);
  set_reference_velocities();
  build_lists_and_extend();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t q = 3 * static_cast<std::size_t>(p_.id[k]);
    p_.fx[k] = s.force[q], p_.fy[k] = s.force[q + 1], p_.fz[k] = s.force[q + 2];
    p_.tx[k] = s.torque[q], p_.ty[k] = s.torque[q + 1], p_.tz[k] = s.torque[q + 2];
  }
  // The springs, stored by id, by the particles' internal indices (SpringStore's keys).
  for (std::size_t k = 0; k < n; ++k) internal_of_id[p_.id[k]] = static_cast<int>(k);
  SpringStore& springs = pending_springs_;
  springs.reset(threads_);
  for (std::size_t m = 0; m < s.spring_i.size(); ++m)
    springs.add(0, internal_of_id[s.spring_i[m]], internal_of_id[s.spring_j[m]], s.spring[3 * m],
                s.spring[3 * m + 1], s.spring[3 * m + 2]);
  springs.finish(static_cast<int>(n));
  restore_springs(0, nf);
  t_ = s.t;
  step_ = s.step;
  rebuilds_ = s.rebuilds;
  rng_.set_state(s.rng);
  // The failure detector starts afresh from the restored state (it never steers the trajectory).
  watch_.clear();
  unwrap_potential_ = 0.0;
  energy_ref_valid_ = false;
}

}  // namespace sift::dem
