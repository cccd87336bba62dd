#include "sift/coupling/pipeline/seeded_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "sift/coupling/pipeline/profile_measures.hpp"
#include "sift/coupling/pipeline/seeded_pde.hpp"

namespace sift::coupling {

CaseFixes pde_fixed_by_case(const Case& c) {
  CaseFixes f;
  f.q = c.is_given("pde.q") || !c.pde_q_file.empty();
  f.D = c.is_given("pde.diffusivity") || !c.pde_D_file.empty();
  f.h = c.is_given("pde.depth");
  f.initial = c.is_given("pde.initial.kind") || c.is_given("pde.initial.phi_large") ||
              !c.pde_initial_file.empty();
  return f;
}

Comparison compare_seeded(const Case& c, double q, double D, double h, const std::vector<double>& t,
                          const std::vector<std::vector<double>>& dem, double S_ref) {
  Comparison cmp;
  cmp.t = t;
  cmp.h = h;
  cmp.q = q;
  cmp.D = D;
  std::vector<double> times;
  for (std::size_t k = 1; k < t.size(); ++k) times.push_back(t[k] - t[0]);
  const CaseFixes fixed = pde_fixed_by_case(c);
  const double h_pde = fixed.h ? c.pde.h : h;
  cmp.pde_params = seeded_pde(c, q, D, h_pde, dem.front(), times);
  continuum::PdeParams& p = cmp.pde_params;
  // Profile files hold heights on [0, pde.depth], which sift run requires with them
  // (check_run_profiles): the PDE then runs on that depth.
  if (fixed.q && !c.pde.q_profile.empty()) p.q_profile = c.pde.q_profile;
  if (fixed.D && !c.pde.D_profile.empty()) {
    p.D_profile = c.pde.D_profile;
    p.scheme = c.pde.scheme;  // seeded_pde's fallback for a D of 0 does not apply
  }
  if (fixed.initial) p.initial = c.pde.initial;
  cmp.pde_solution = continuum::solve(p);
  const auto rows = pde_rows(cmp.pde_solution, compare_cells);
  for (int i = 0; i < compare_cells; ++i) cmp.z.push_back((i + 0.5) / compare_cells * h);
  std::vector<double> S_pde;
  for (std::size_t k = 0; k < t.size(); ++k) {
    // Row 0 is the PDE's own initial state: the DEM's at t_e unless the case fixes it.
    const std::vector<double> pde =
        k == 0 ? (fixed.initial ? pde_row(cmp.pde_solution, 0, compare_cells) : dem.front())
               : std::vector<double>(rows.begin() + (k - 1) * compare_cells,
                                     rows.begin() + k * compare_cells);
    cmp.phi_dem.insert(cmp.phi_dem.end(), dem[k].begin(), dem[k].end());
    cmp.phi_pde.insert(cmp.phi_pde.end(), pde.begin(), pde.end());
    double l1 = 0;
    for (int i = 0; i < compare_cells; ++i) l1 += std::abs(dem[k][i] - pde[i]) / compare_cells;
    cmp.l1.push_back(l1);
    cmp.com_dem.push_back(centre_of_mass(dem[k], h));
    // Both on the DEM's depth (the profiles are compared at equal z/h): the verdict's centre-of-
    // mass error and rise are then one comparison whatever depth the PDE ran on.
    cmp.com_pde.push_back(centre_of_mass(pde, h));
    S_pde.push_back(segregation_index(pde));
  }
  cmp.t90_pde = time_to_90(t, S_pde, S_ref);
  cmp.mean_l1 = mean_of(std::span(cmp.l1).subspan(1));
  for (std::size_t k = 0; k < t.size(); ++k)
    cmp.max_com_error = std::max(cmp.max_com_error, std::abs(cmp.com_dem[k] - cmp.com_pde[k]) / h);
  cmp.rise_dem = cmp.com_dem.back() - cmp.com_dem.front();
  cmp.rise_pde = cmp.com_pde.back() - cmp.com_pde.front();
  return cmp;
}

}  // namespace sift::coupling
