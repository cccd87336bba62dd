#pragma once
// Parameters of a DEM chute run, in scaled units: lengths in small diameters d_s, time in
// sqrt(d_s/g), mass in small-particle mass (so the particle density is 6/pi). The case reader
// converts SI cases into these units once; the engine never sees SI.
#include <cstdint>

namespace sift::dem {

// Where a contact's tangential part acts. contact_point is DESIGN §2: at the middle of the
// overlap, lever arm l_i = a_i - delta/2 in the surface velocity and in the torque (the floor
// wall alike). lammps is LAMMPS's convention, for cross-checks against that engine
// (docs/engines.md): pair granular takes the full radius a_i in the surface velocity and
// a_i - delta/2 in the torque, fix wall/gran the full radius in both.
enum class LeverArm { contact_point, lammps };

struct DemParams {
  int n_small = 1000;          // flowing small particles
  int n_large = 296;           // flowing large particles (equal volumes at size_ratio 1.5)
  double size_ratio = 1.5;     // d_l / d_s
  double length = 20.0;        // L_x, periodic
  double width = 5.0;          // L_y, periodic
  double angle_deg = 25.0;     // inclination theta
  double contact_time = 0.005; // t_c
  double restitution = 0.6;    // r_c, normal coefficient of restitution
  double friction = 0.8;       // mu, Coulomb sliding friction (particles, base and floor)
  double time_step = 0.005 / 50;  // dt
  double t_end = 10.0;
  std::uint64_t seed = 1;
  int threads = 1;

  double tangential_stiffness_ratio = 2.0 / 7.0;  // k_t / k_n
  double tangential_damping_ratio = 1.0;          // gamma_t / gamma_n
  LeverArm lever_arm = LeverArm::contact_point;
  double skin = 0.2;                              // Verlet-list skin (adaptive: the largest)
  // Choose each build's skin for the cheapest step (neighbor/adaptive_skin.hpp); off: always
  // `skin`.
  bool adaptive_skin = true;
  double base_coverage = 0.9;   // fraction of the random-sequential-addition jamming limit
  int base_layers = 1;          // 1: monolayer on z = 0; more: a thicker disordered base
  double fill_fraction = 0.3;   // solid fraction of the initial loose random packing
  bool allow_large_time_step = false;
  // The settling phase before t = 0 (Engine::settle), run by `sift run` on a fresh start when
  // settle_speed > 0: speeds capped at settle_speed, for at most settle_max_time. Off by default:
  // the flow then starts, as in the seed paper, from the loose packing falling onto the base.
  double settle_speed = 0.0;
  double settle_max_time = 200.0;
};

}  // namespace sift::dem
