#include "sift/coupling/pipeline/seeded_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "sift/coupling/pipeline/profile_measures.hpp"
#include "sift/coupling/pipeline/seeded_pde.hpp"

namespace sift::coupling {

Comparison compare_seeded(const Case& c, double q, double D, double h, const std::vector<double>& t,
                          const std::vector<std::vector<double>>& dem, double S_ref) {
  Comparison cmp;
  cmp.t = t;
  cmp.h = h;
  cmp.q = q;
  cmp.D = D;
  std::vector<double> times;
  for (std::size_t k = 1; k < t.size(); ++k) times.push_back(t[k] - t[0]);
  cmp.pde_params = seeded_pde(c, q, D, h, dem.front(), times);
  cmp.pde_solution = continuum::solve(cmp.pde_params);
  const auto rows = pde_rows(cmp.pde_solution, compare_cells);
  for (int i = 0; i < compare_cells; ++i) cmp.z.push_back((i + 0.5) / compare_cells * h);
  std::vector<double> S_pde;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const std::vector<double> pde =
        k == 0 ? dem.front() : std::vector<double>(rows.begin() + (k - 1) * compare_cells,
                                                   rows.begin() + k * compare_cells);
    cmp.phi_dem.insert(cmp.phi_dem.end(), dem[k].begin(), dem[k].end());
    cmp.phi_pde.insert(cmp.phi_pde.end(), pde.begin(), pde.end());
    double l1 = 0;
    for (int i = 0; i < compare_cells; ++i) l1 += std::abs(dem[k][i] - pde[i]) / compare_cells;
    cmp.l1.push_back(l1);
    cmp.com_dem.push_back(centre_of_mass(dem[k], h));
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
