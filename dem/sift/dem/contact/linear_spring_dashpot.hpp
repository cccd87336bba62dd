#pragma once
// Linear spring-dashpot contact with a tangential spring and Coulomb sliding (Cundall & Strack,
// Geotechnique 29 (1979) 47; the form of Silbert et al., PRE 64 (2001) 051302, and of LAMMPS
// pair gran/hooke/history and LIGGGHTS hooke/tangential_history).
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
// The law is a value type with inline code only: no logging, throwing or allocation, so the
// pair loop that calls it is a plain loop the compiler can inline and schedule.
#include "sift/dem/contact/pair_params.hpp"

#include <cmath>

namespace sift::dem {

struct LinearSpringDashpot {
  // delta > 0, (nx, ny, nz) unit normal, (vx, vy, vz) relative surface velocity at c,
  // xi: spring in/out, dt: time step. Returns the normal force f_n (along n) and writes the
  // tangential force f_t on i; the caller forms f = f_n n + f_t (kept apart so the torque
  // -l n x f_t carries no round-off from the normal part).
  static inline double evaluate(const PairParams& p, double delta, double nx, double ny,
                                double nz, double vx, double vy, double vz, double& xix,
                                double& xiy, double& xiz, double dt, double& ftx, double& fty,
                                double& ftz) {
    const double vn = vx * nx + vy * ny + vz * nz;
    const double vtx = vx - vn * nx, vty = vy - vn * ny, vtz = vz - vn * nz;

    // Turn the spring into the current tangent plane, keeping its length.
    const double xi2 = xix * xix + xiy * xiy + xiz * xiz;
    const double xin = xix * nx + xiy * ny + xiz * nz;
    double sx = xix - xin * nx, sy = xiy - xin * ny, sz = xiz - xin * nz;
    const double s2 = sx * sx + sy * sy + sz * sz;
    const double keep = s2 > 0.0 ? std::sqrt(xi2 / s2) : 1.0;
    sx = sx * keep + vtx * dt;
    sy = sy * keep + vty * dt;
    sz = sz * keep + vtz * dt;

    const double fn = p.kn * delta - p.gn * vn;
    ftx = -p.kt * sx - p.gt * vtx;
    fty = -p.kt * sy - p.gt * vty;
    ftz = -p.kt * sz - p.gt * vtz;
    const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
    const double fmax = p.mu * std::fabs(fn);
    if (ft2 > fmax * fmax) {
      const double scale = fmax / std::sqrt(ft2);
      ftx *= scale;
      fty *= scale;
      ftz *= scale;
      sx = -(ftx + p.gt * vtx) * p.inv_kt;
      sy = -(fty + p.gt * vty) * p.inv_kt;
      sz = -(ftz + p.gt * vtz) * p.inv_kt;
    }
    xix = sx;
    xiy = sy;
    xiz = sz;
    return fn;
  }
};

}  // namespace sift::dem
