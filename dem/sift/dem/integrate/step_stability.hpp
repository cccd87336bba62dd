#pragma once
// Whether the engine's step is stable for the stiff, damped modes of a packing: what a case's
// contact time, restitution, tangential ratios and time step allow, decided before a run.
//
// The step (velocity_verlet.hpp) evaluates the dashpots and the tangential spring's increment
// with the half-step velocities. For one linear mode x'' = -w^2 x - g x', with W = (w dt)^2,
// G = g dt and u the half-step velocity (times dt), the step is the map
//   u <- (1 - G) u - W x,  x <- x + u
// (trace 2 - W - G, determinant 1 - G). By Jury's conditions its spectral radius is at most 1
// exactly when W + 2G <= 4: undamped up to w dt = 2, without a spring up to g dt = 2 (the
// explicit dashpot overshoots beyond). Damping shrinks the first limit, so a strongly damped
// contact is unstable at time steps where an elastic one is fine.
//
// The modes of a contact (LinearSpringDashpot; k and gamma are both proportional to the pair's
// reduced mass m_ij, so every pair type has the same modes):
//   normal:     w^2 = k_n/m_ij,                    g = gamma_n/m_ij;
//   tangential: w^2 = 3.5 k_t/m_ij, g = 3.5 gamma_t/m_ij, for the contact point of solid spheres
//               (1/m + a^2/I = 3.5/m per sphere: the spring drives translation and rotation).
// In a packing, contacts move together: the stiffest collective modes reach z times a single
// contact's (w^2, g) (a chain's fastest mode: z = 2). Measured on the engine (docs/dem.md,
// "Damped contacts and the time step"): blow-ups set in at z = 1.55 (tangential) on the quick
// case and at z = 1.9-2.05 on the paper's soft scene, where its loose packing lands; no normal
// mode was unstable up to z = 3.4. The guard asks stability up to packing_mode_factor.
#include "sift/dem/dem_params.hpp"

namespace sift::dem {

// The spectral radius of one step for the mode (w dt, g dt).
double step_amplification(double w_dt, double g_dt);
// The largest dt at which the mode (w, g) is stable: the root of (w dt)^2 + 2 g dt = 4.
double stable_step_limit(double w, double g);

inline constexpr double packing_mode_factor = 2.5;

struct StepStability {
  bool stable = true;
  const char* part = "";  // the unstable part: "normal" or "tangential"
  double radius = 1.0;    // the largest spectral radius over that part's modes
  // The largest dt / t_c at which both parts are stable (with the case's restitution and ratios).
  double max_step_fraction = 0.0;
};

// Every mode of both parts up to packing_mode_factor times a contact's, at p's contact time,
// restitution, tangential ratios and time step (friction 0: no tangential force, no
// tangential modes).
StepStability packing_step_stability(const DemParams& p);

}  // namespace sift::dem
