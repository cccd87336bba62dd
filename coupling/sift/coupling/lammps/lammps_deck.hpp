#pragma once
// The case as LAMMPS input: the scene as a data file (atom_style sphere) and one input deck per
// run segment, so that LAMMPS integrates the same particles under the same contact law as sift's
// engine (DESIGN §2; the mapping is written out in docs/engines.md):
//   pair_style granular, per type pair: hooke k_n eta_n  tangential linear_history k_t x_t mu
//   damping mass_velocity, with k_n = m_ij (pi^2 + ln^2 r_c)/t_c^2 from the pair's reduced mass
//   m_ij (dem::LinearSpringDashpot::from_collision), eta_n = gamma_n / m_ij = -2 ln r_c / t_c (mass_velocity
//   damping multiplies it by m_ij again), k_t = (k_t/k_n) k_n, x_t = gamma_t/gamma_n;
//   the base particles (type 3) frozen by `fix freeze`, so LAMMPS uses m_ij = m_i against them as
//   sift does; the floor wall z = 0 as one `fix wall/gran` per flowing type (its k_n follows the
//   particle's mass), whose per-atom contact forces are dumped for the coarse-graining.
// LAMMPS runs in units lj with sift's scaled units: d_s = 1, |g| = 1, density 6/pi (m_s = 1).
#include <ostream>
#include <string>
#include <vector>

#include "sift/dem/dem_params.hpp"
#include "sift/dem/scene/scene.hpp"

namespace sift::coupling::lammps {

// LAMMPS atom types: sift species + 1 (small 1, large 2, base 3).
inline constexpr int n_types = 3;

// The coefficients of one LAMMPS type pair (type_j = 0: the floor wall of type_i's group).
struct PairCoeffs {
  int type_i = 1, type_j = 1;
  double kn = 0, eta_n = 0, kt = 0, x_t = 0, mu = 0;
};
// Every flowing-flowing and flowing-base type pair and each flowing type's wall.
std::vector<PairCoeffs> pair_coeffs(const dem::DemParams& p);

// The scene as a LAMMPS data file; LAMMPS ids are sift ids + 1.
void write_data_file(std::ostream& out, const dem::Scene& scene, const dem::DemParams& p);

// One segment of the run: from the data file (the first) or the previous segment's restart
// file, `steps` steps, dumps every `dump_every` steps, a restart file at the end.
struct Segment {
  std::string start_file;    // data file (first segment) or restart file
  bool from_restart = false;
  long long steps = 0;
  long long dump_every = 1;
  std::string atoms_dump, pairs_dump, restart_out;
};

// The dumps' columns, read by sift's LAMMPS reader (coupling/interop/lammps_reader.cpp): the
// particle dump carries the floor wall's force on each atom as v_wall_fx, v_wall_fy, v_wall_fz.
std::string input_deck(const dem::DemParams& p, const dem::Scene& scene, const Segment& s);

}  // namespace sift::coupling::lammps
