#include "sift/coupling/pipeline/seeded_pde.hpp"

#include <gsl/gsl_interp.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "sift/coupling/pipeline/profile_measures.hpp"

namespace sift::coupling {

namespace {

struct GslInterpFree {
  void operator()(gsl_interp* p) const { gsl_interp_free(p); }
};
struct GslAccelFree {
  void operator()(gsl_interp_accel* p) const { gsl_interp_accel_free(p); }
};

}  // namespace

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
  // central and central4 need diffusion; a fit that did not converge leaves D = 0, and the
  // comparison must still be made (with the bounded default scheme) rather than lose the run.
  if ((p.scheme == continuum::Scheme::central4 || p.scheme == continuum::Scheme::central) &&
      !(D > 0))
    p.scheme = continuum::Scheme::godunov_muscl;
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

std::vector<double> pde_row(const continuum::PdeSolution& s, int k, int cells) {
  const int nz = s.nz();
  const auto row = s.row(k);
  if (nz < 2) return std::vector<double>(cells, row[0]);  // GSL's linear interpolation needs 2
  // Solution cells at their centres, in cell units; outside the outer centres the value is held.
  std::vector<double> centre(nz);
  for (int j = 0; j < nz; ++j) centre[j] = j;
  const std::unique_ptr<gsl_interp, GslInterpFree> interp(gsl_interp_alloc(gsl_interp_linear, nz));
  const std::unique_ptr<gsl_interp_accel, GslAccelFree> accel(gsl_interp_accel_alloc());
  gsl_interp_init(interp.get(), centre.data(), row.data(), nz);
  std::vector<double> out;
  for (int i = 0; i < cells; ++i) {
    const double x = std::clamp((i + 0.5) / cells * nz - 0.5, 0.0, nz - 1.0);
    out.push_back(gsl_interp_eval(interp.get(), centre.data(), row.data(), x, accel.get()));
  }
  return out;
}

std::vector<double> pde_rows(const continuum::PdeSolution& s, int cells) {
  std::vector<double> out;
  for (int k = 1; k < s.nt(); ++k) {
    const std::vector<double> row = pde_row(s, k, cells);
    out.insert(out.end(), row.begin(), row.end());
  }
  return out;
}

}  // namespace sift::coupling
