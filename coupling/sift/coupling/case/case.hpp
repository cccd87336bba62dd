#pragma once
// A resolved case (DESIGN §6): plain structs, read and validated once by case_reader, then passed
// by const reference. All values are held in scaled units (d_s, sqrt(d_s/g), small-particle
// mass); an SI case converts once on reading and Units converts back for output.
#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "sift/continuum/pde_params.hpp"
#include "sift/cg/cg_params.hpp"
#include "sift/dem/dem_params.hpp"

namespace sift::coupling {

// Physical dimension of a case key, for SI <-> scaled conversion.
enum class Dim { none, length, time, velocity, diffusivity };

struct Units {
  bool si = false;          // [dem.units] present: inputs and outputs in SI
  double d_s = 1.0;         // small diameter [m]
  double density = 1.0;     // particle density [kg/m^3]
  double gravity = 1.0;     // |g| [m/s^2]

  double length() const { return si ? d_s : 1.0; }
  double time() const { return si ? std::sqrt(d_s / gravity) : 1.0; }
  double mass() const { return si ? density * std::numbers::pi * d_s * d_s * d_s / 6.0 : 1.0; }
  double scale(Dim d) const {
    switch (d) {
      case Dim::none: return 1.0;
      case Dim::length: return length();
      case Dim::time: return time();
      case Dim::velocity: return length() / time();
      case Dim::diffusivity: return length() * length() / time();
    }
    return 1.0;
  }
  // user value -> scaled, and back
  double to_scaled(double v, Dim d) const { return v / scale(d); }
  double to_user(double v, Dim d) const { return v * scale(d); }
};

struct OutputParams {
  double frames_interval = 0.0;      // simulated time between particle snapshots; 0 = none
  bool contacts = false;             // store contacts with each frame
  double checkpoint_interval = 600;  // wall seconds between checkpoints
};

// Tolerances of the PDE-versus-DEM verdict (DESIGN §4, §8 /compare).
struct VerifyParams {
  double l1_max = 0.15;        // largest allowed window-mean L1 distance of phi_l profiles
  double com_max = 0.1;        // largest allowed centre-of-mass difference, in units of h
  bool require_rise = true;    // large particles must rise (w_l - w > 0 on average)
  double rise_max = 0.5;       // largest relative error of the PDE's centre-of-mass rise
  // Which measured q seeds the PDE of the verdict: eq9 (B g cos(theta) / c, the seed paper's
  // route), wrel (w_l - w = q <phi_s>_l), com (initial centre-of-mass slope), pde_fit.
  enum class QRoute { eq9, wrel, com, pde_fit };
  QRoute q_route = QRoute::eq9;
};

// sift run compares DEM and PDE profiles on this many cells of [0, h] and solves its PDE on as
// many unless the case gives pde.cells (pipeline's compare_cells).
inline constexpr int run_comparison_cells = 100;

// Bounds on the work and memory a case may imply, so that a typo (dem.length = 1e308,
// cg.dz = 1e-7, time_step = "tc/1e308") is refused by `sift check` instead of exhausting the
// machine; a user with a bigger machine raises them.
struct LimitParams {
  double max_particles = 1e7;        // flowing + (estimated) base particles
  double max_particle_steps = 1e14;  // particles x time steps (the stiff paper case: 9e11)
  double max_profile_values = 1e9;   // values the coarse-graining holds (8 bytes each: 8 GB)
  double max_pde_cell_steps = 1e10;  // cells x steps of sift pde's explicit integrator (minutes)
  double max_cg_kernel_terms = 1e13; // the coarse-graining's kernel terms, all samples (hours)
};

// Which DEM runs the particles: sift's own engine (dem/), or LAMMPS driven through its input
// deck and dumps (coupling/lammps/, docs/engines.md). Both feed the same coarse-graining.
enum class DemEngine { sift, lammps };

struct Case {
  std::string path;            // the case file ("" for a string); relative files resolve from it
  std::string time_step_rule;  // "tc/50" when dem.time_step was given as a rule, else ""
  Units units;
  DemEngine engine = DemEngine::sift;
  dem::DemParams dem;
  cg::CgParams cg;
  continuum::PdeParams pde;
  OutputParams output;
  VerifyParams verify;
  LimitParams limits;
  std::string pde_q_file, pde_D_file, pde_initial_file;  // profile files, as given
  std::set<std::string> given;  // dotted keys set by the file or --set (the rest are defaults)

  bool is_given(const std::string& key) const { return given.count(key) > 0; }
};

}  // namespace sift::coupling
