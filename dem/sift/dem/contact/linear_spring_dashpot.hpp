#pragma once
// Linear spring-dashpot contact with a tangential spring and Coulomb sliding (Cundall & Strack,
// Geotechnique 29 (1979) 47; the form of Silbert et al., PRE 64 (2001) 051302, and of LAMMPS
// pair gran/hooke/history and LIGGGHTS hooke/tangential_history). The interface every law has is
// in contact_geometry.hpp.
//
// Geometry (DESIGN §2), for particles i, j with radii a_i, a_j at r_i, r_j:
//   n = (r_i - r_j)/|r_i - r_j|  (unit normal pointing from j to i),
//   delta = a_i + a_j - |r_i - r_j| > 0 (overlap),
//   contact point c = r_i - (a_i - delta/2) n, lever arms l_i = a_i - delta/2, l_j = a_j - delta/2,
//   relative velocity of i's surface with respect to j's at c:
//   v = v_i - v_j - (l_i w_i + l_j w_j) x n,   v_n = v.n,   v_t = v - v_n n.
// For the floor wall (z = 0, at rest) n = e_z, delta = a_i - z_i, l_j = 0 and v_j = w_j = 0: the
// same formulas with j a half-space, so c is the middle of the overlap region, at z = -delta/2.
//
// Force on i (the force on j is its negative), all in scaled units (mass, length, time):
//   normal:     f_n = (k_n delta - gamma_n v_n) n. No clamping at f_n < 0: the overlap of a
//               binary collision then lasts exactly t_c and the rebound is exactly r_c.
//   tangential: the stored spring xi (a length) is first turned into the current tangent plane
//               keeping its length (the contact rotates rigidly with the pair), then
//               xi += v_t dt,  f_t = -k_t xi - gamma_t v_t.
//               If |f_t| > mu |f_n| the contact slides: f_t is scaled to length mu |f_n| and the
//               spring is reset to the value that gives it, xi = -(f_t + gamma_t v_t)/k_t, so
//               |f_t| <= mu |f_n| holds to round-off and xi stays in the tangent plane.
// Torque on i: (c - r_i) x f = -l_i n x f_t; on j: -l_j n x f_t (normal parts have no moment).
// No rolling or twisting resistance.
//
// Parameters of every species pair, derived from the contact duration t_c and the normal
// restitution r_c with the pair's own reduced mass, so that all pairs share t_c and r_c:
//   k_n = m_ij (pi^2/t_c^2 + (ln r_c / t_c)^2),   gamma_n = -2 m_ij ln(r_c) / t_c,
//   k_t = (k_t/k_n) k_n,                          gamma_t = (gamma_t/gamma_n) gamma_n,
// m_ij = m_i m_j/(m_i + m_j) for two flowing particles and m_ij = m_i (the flowing particle's
// mass) against a fixed base particle or the floor wall. With these, the linear spring-dashpot
// oscillator m_ij x'' + gamma_n x' + k_n x = 0 has damped frequency omega = pi/t_c (so the overlap
// lasts exactly t_c) and rebounds with exp(-gamma_n t_c/(2 m_ij)) = r_c (DESIGN §2; Luding,
// Granular Matter 10 (2008) 235, eqs. 4-6).
#include <cmath>
#include <stdexcept>
#include <string>

#include "sift/dem/contact/contact_geometry.hpp"
#include "sift/dem/dem_params.hpp"

namespace sift::dem {

struct LinearSpringDashpot {
  struct Params {
    double kn = 0.0;     // normal stiffness        [mass / time^2]
    double gn = 0.0;     // normal damping          [mass / time]
    double kt = 0.0;     // tangential stiffness    [mass / time^2]
    double gt = 0.0;     // tangential damping      [mass / time]
    double mu = 0.0;     // Coulomb friction coefficient
    double inv_kt = 0.0; // 1/k_t (0 when k_t = 0), so the loop multiplies instead of divides
  };

  // The parameters of a pair with reduced mass m_ij that collides in t_c with restitution r_c.
  static Params from_collision(double m_ij, double t_c, double r_c, double mu, double kt_ratio,
                                 double gt_ratio) {
    if (!(t_c > 0.0)) throw std::invalid_argument("contact_time must be > 0, got " + std::to_string(t_c));
    if (!(r_c > 0.0 && r_c <= 1.0))
      throw std::invalid_argument("restitution must be in (0, 1], got " + std::to_string(r_c));
    if (!(m_ij > 0.0)) throw std::invalid_argument("reduced mass must be > 0");
    const double lr = std::log(r_c);
    Params p;
    p.kn = m_ij * (M_PI * M_PI / (t_c * t_c) + lr * lr / (t_c * t_c));
    p.gn = -2.0 * m_ij * lr / t_c;
    p.kt = kt_ratio * p.kn;
    p.gt = gt_ratio * p.gn;
    p.mu = mu;
    p.inv_kt = p.kt > 0.0 ? 1.0 / p.kt : 0.0;
    return p;
  }
  // The linear law needs no radius: t_c and r_c fix k_n and gamma_n with the reduced mass.
  static Params pair_params(const ContactPair& pair, const DemParams& d) {
    return from_collision(pair.m_ij, d.contact_time, d.restitution, d.friction,
                            d.tangential_stiffness_ratio, d.tangential_damping_ratio);
  }

  static inline ContactForce evaluate(const Params& p, const ContactGeometry& g,
                                      TangentialSpring& xi, double dt) {
    const double nx = g.nx, ny = g.ny, nz = g.nz;
    const double vn = g.vx * nx + g.vy * ny + g.vz * nz;
    const double vtx = g.vx - vn * nx, vty = g.vy - vn * ny, vtz = g.vz - vn * nz;

    // Turn the spring into the current tangent plane, keeping its length.
    const double xi2 = xi.x * xi.x + xi.y * xi.y + xi.z * xi.z;
    const double xin = xi.x * nx + xi.y * ny + xi.z * nz;
    double sx = xi.x - xin * nx, sy = xi.y - xin * ny, sz = xi.z - xin * nz;
    const double s2 = sx * sx + sy * sy + sz * sz;
    const double keep = s2 > 0.0 ? std::sqrt(xi2 / s2) : 1.0;
    sx = sx * keep + vtx * dt;
    sy = sy * keep + vty * dt;
    sz = sz * keep + vtz * dt;

    ContactForce f;
    f.normal = p.kn * g.delta - p.gn * vn;
    f.tx = -p.kt * sx - p.gt * vtx;
    f.ty = -p.kt * sy - p.gt * vty;
    f.tz = -p.kt * sz - p.gt * vtz;
    const double ft2 = f.tx * f.tx + f.ty * f.ty + f.tz * f.tz;
    const double fmax = p.mu * std::fabs(f.normal);
    if (ft2 > fmax * fmax) {
      const double scale = fmax / std::sqrt(ft2);
      f.tx *= scale;
      f.ty *= scale;
      f.tz *= scale;
      sx = -(f.tx + p.gt * vtx) * p.inv_kt;
      sy = -(f.ty + p.gt * vty) * p.inv_kt;
      sz = -(f.tz + p.gt * vtz) * p.inv_kt;
    }
    xi.x = sx;
    xi.y = sy;
    xi.z = sz;
    return f;
  }

  // The energy stored in the contact's springs: k_n delta^2 / 2 + k_t |xi|^2 / 2.
  static double elastic_energy(const Params& p, double delta, const TangentialSpring& xi) {
    return 0.5 * p.kn * delta * delta + 0.5 * p.kt * (xi.x * xi.x + xi.y * xi.y + xi.z * xi.z);
  }
};

}  // namespace sift::dem
