#include "sift/coupling/lammps/step_forces.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "sift/dem/contact/linear_spring_dashpot.hpp"
#include "sift/error.hpp"

namespace sift::coupling::lammps {

namespace {

constexpr long base_type = 3;  // frozen by the deck's fix freeze

// The closing half kick of one atom: its change of velocity and of spin.
struct HalfKick {
  Eigen::Vector3d v, dv, dw;  // v(t + dt) and the kick's changes
  double radius, mass;
  bool frozen;
};

}  // namespace

void restore_step_forces(interop::RawFrame& frame, const dem::DemParams& p) {
  const double h = 0.5 * p.time_step;
  std::unordered_map<long, HalfKick> kick;
  kick.reserve(frame.particles.size());
  for (const auto& a : frame.particles) {
    if (!a.has_force || !(a.mass > 0))
      throw ConfigError(frame.particle_file, static_cast<int>(a.line), "", "",
                        "atom " + std::to_string(a.id) + " has no force, torque or mass",
                        "columns fx fy fz tqx tqy tqz mass, as sift's deck dumps them");
    const bool frozen = a.species == base_type;
    const double inertia = 0.4 * a.mass * a.radius * a.radius;  // LAMMPS's solid sphere
    HalfKick k{a.velocity, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), a.radius, a.mass,
               frozen};
    if (!frozen) k.dv = h * a.force / a.mass, k.dw = h * a.torque / inertia;
    kick.emplace(a.id, k);
  }
  for (auto& c : frame.contacts) {
    if (c.id_j == interop::RawContact::wall) continue;  // fix wall/gran's forces are the step's
    const auto ki = kick.find(c.id_i), kj = kick.find(c.id_j);
    if (ki == kick.end() || kj == kick.end())
      throw ConfigError(frame.contact_file, static_cast<int>(c.line), "", "",
                        "contact " + std::to_string(c.id_i) + "-" + std::to_string(c.id_j) +
                            " names an atom not in the particle frame",
                        "the atoms of the dump custom at the same step");
    const HalfKick &i = ki->second, &j = kj->second;
    const double m_ij = i.frozen ? j.mass : j.frozen ? i.mass : i.mass * j.mass / (i.mass + j.mass);
    const auto law = dem::LinearSpringDashpot::from_collision(
        m_ij, p.contact_time, p.restitution, p.friction, p.tangential_stiffness_ratio,
        p.tangential_damping_ratio);
    const double r = c.branch.norm();
    if (!(r > 0))
      throw ConfigError(frame.contact_file, static_cast<int>(c.line), "", "",
                        "contact " + std::to_string(c.id_i) + "-" + std::to_string(c.id_j) +
                            " has no separation vector",
                        "LAMMPS's pair/local columns p10-p12 (x_I - x_J)");
    const Eigen::Vector3d n = c.branch / r;  // from j to i
    // Each atom's share of the closing half kick's change of the relative normal velocity and
    // of the relative surface velocity at the contact (i's minus j's).
    auto tangential = [&](const Eigen::Vector3d& dv, const Eigen::Vector3d& dw, double a) {
      return Eigen::Vector3d(dv - dv.dot(n) * n - (a * dw).cross(n));
    };
    const double dn_i = i.dv.dot(n), dn_j = -j.dv.dot(n);
    const Eigen::Vector3d dt_i = tangential(i.dv, i.dw, i.radius),
                          dt_j = tangential(-j.dv, j.dw, j.radius);

    // The step's normal force, from the atoms alone: k_n delta - gamma_n v_n(t + dt/2).
    const double delta = i.radius + j.radius - r;
    const double vn_step = (i.v - j.v).dot(n) - dn_i - dn_j;
    const double fn = law.kn * delta - law.gn * vn_step;
    // Was j's velocity in pair/local's evaluation v(t + dt) (an atom of this rank) or still
    // v(t + dt/2) (a ghost: LAMMPS communicates velocities before the force evaluation, not
    // after the closing kick)? The dumped normal force tells.
    const Eigen::Vector3d fn_dumped = c.force - c.tangential;
    const double dumped = fn_dumped.dot(n);
    const double with_j = fn - law.gn * (dn_i + dn_j), without_j = fn - law.gn * dn_i;
    const double s = std::abs(dumped - with_j) <= std::abs(dumped - without_j) ? 1.0 : 0.0;

    // The step's tangential force: the dumped one before its Coulomb cut, T, plus gamma_t times
    // the half kick's change of the surface velocity as pair/local saw it.
    const Eigen::Vector3d g = law.gt * (dt_i + s * dt_j);
    const Eigen::Vector3d& ft_dumped = c.tangential;
    const double ft_len = ft_dumped.norm();
    const double bound = law.mu * std::abs(fn);  // the step's Coulomb bound
    Eigen::Vector3d ft = ft_dumped + g;
    if (ft_len >= law.mu * std::abs(dumped) * (1 - 1e-9)) {
      // On the dumped bound: T = lambda e, with |lambda e + g| = mu |F_n| of the step. A bound
      // of zero (mu = 0, or no normal force) leaves no tangential force in the step either.
      if (!(ft_len > 0) || !(bound > 0)) {
        ft.setZero();
      } else {
        const Eigen::Vector3d e = ft_dumped / ft_len;
        const double eg = e.dot(g), disc = eg * eg - g.squaredNorm() + bound * bound;
        const double lambda = disc >= 0 ? -eg + std::sqrt(disc) : ft_len;
        ft = std::max(lambda, ft_len) * e + g;
        if (ft.norm() > bound) ft *= bound / ft.norm();  // round-off in disc
      }
    }
    c.tangential = ft;
    c.force = fn * n + ft;
  }
}

}  // namespace sift::coupling::lammps
