#pragma once
// Analysis step 4: the PDE seeded with a q route and D from the DEM profile at t_e, compared with
// the DEM window by window: L1 distance of the phi_l profiles, centres of mass, the rise of the
// large particles' centre of mass and the time to 90% segregation.
#include <string>
#include <vector>

#include "sift/continuum/solve.hpp"
#include "sift/coupling/case/case.hpp"

namespace sift::coupling {

struct Comparison {
  std::vector<double> t;                     // window mid-times compared (from t_e)
  std::vector<double> z;                     // PDE cell centres on [0, h]
  std::vector<double> phi_dem, phi_pde;      // nt x nz
  std::vector<double> l1, com_dem, com_pde;  // nt
  double h = 0, q = 0, D = 0;                // h: the DEM's depth (the PDE's: pde_params.h)
  std::string q_source;                      // the route that gave q (verify.q_route), or "case"
  double t90_dem = 0, t90_pde = 0;           // time to 90% segregation (NaN if not reached)
  double mean_l1 = 0, max_com_error = 0;     // com error in units of h
  double mean_w_rel = 0;
  double rise_dem = 0, rise_pde = 0;         // centre-of-mass rise from t_e to the last window
  bool pass = false;
  std::string verdict_reason;
  continuum::PdeParams pde_params;     // the seeded PDE (scaled units), for /pde
  continuum::PdeSolution pde_solution;
};

// What the case fixes of the seeded PDE in sift run (DESIGN §6: q, D, h and the initial profile
// come from the DEM unless the case gives them): pde.q or pde.q_file, pde.diffusivity or
// pde.diffusivity_file, pde.depth, pde.initial (kind, phi_large or file).
struct CaseFixes {
  bool q = false, D = false, h = false, initial = false;
};
CaseFixes pde_fixed_by_case(const Case& c);

// dem[k]: the DEM's phi_l at t[k] on compare_cells cells of [0, h]; dem[0] at t[0] = t_e seeds
// the PDE. S_ref: the steady segregation index that "90%" refers to. Fills everything but
// q_source, t90_dem, mean_w_rel and the verdict.
// Where the case fixes them (pde_fixed_by_case), the PDE runs with the case's q (or q(z)), D (or
// D(z)), depth and initial state instead. Profiles are compared at equal z/h, and the PDE's
// centres of mass are on the DEM's depth like the DEM's, so that the rise and the
// centre-of-mass error compare like with like when the PDE ran on another depth.
Comparison compare_seeded(const Case& c, double q, double D, double h, const std::vector<double>& t,
                          const std::vector<std::vector<double>>& dem, double S_ref);

}  // namespace sift::coupling
