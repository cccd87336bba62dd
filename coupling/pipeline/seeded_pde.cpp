#include "sift/coupling/pipeline/seeded_pde.hpp"

#include <algorithm>
#include <cmath>

#include "sift/coupling/pipeline/profile_measures.hpp"

namespace sift::coupling {

continuum::PdeParams seeded_pde(const Case& c, double q, double D, double h,
                                const std::vector<double>& phi0, const std::vector<double>& times) {
  continuum::PdeParams p;
  p.q = q;
  p.D = D;
  p.h = h;
  p.cells = c.is_given("pde.cells") ? c.pde.cells : compare_cells;
  p.rtol = c.pde.rtol;
  p.atol = c.pde.atol;
  // Every numerical setting of the case's [pde] (sift pde honours them all; so must sift run).
  p.scheme = c.pde.scheme;
  p.limiter = c.pde.limiter;
  p.integrator = c.pde.integrator;
  p.cfl = c.pde.cfl;
  p.peclet_switch = c.pde.peclet_switch;
  p.t_end = times.back();
  p.output_times = times;
  p.initial.kind = continuum::InitialKind::profile;
  const int n = static_cast<int>(phi0.size());
  // Profile points at the cell centres plus the two ends, so it covers [0, h].
  p.initial.profile.z.push_back(0.0);
  p.initial.profile.value.push_back(phi0.front());
  for (int i = 0; i < n; ++i) {
    p.initial.profile.z.push_back((i + 0.5) / n * h);
    p.initial.profile.value.push_back(phi0[i]);
  }
  p.initial.profile.z.push_back(h);
  p.initial.profile.value.push_back(phi0.back());
  return p;
}

std::vector<double> pde_rows(const continuum::PdeSolution& s, int cells) {
  std::vector<double> out;
  for (int k = 1; k < s.nt(); ++k) {
    const auto row = s.row(k);
    const int nz = s.nz();
    for (int i = 0; i < cells; ++i) {
      const double x = (i + 0.5) / cells * nz - 0.5;
      const int a = std::clamp(static_cast<int>(std::floor(x)), 0, nz - 1);
      const int b = std::min(a + 1, nz - 1);
      const double w = std::clamp(x - a, 0.0, 1.0);
      out.push_back((1 - w) * row[a] + w * row[b]);
    }
  }
  return out;
}

}  // namespace sift::coupling
