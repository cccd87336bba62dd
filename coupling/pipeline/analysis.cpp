#include "sift/coupling/pipeline/analysis.hpp"

#include <fmt/core.h>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <limits>
#include <memory>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "sift/continuum/solve.hpp"
#include "sift/coupling/pipeline/q_routes.hpp"
#include "sift/coupling/pipeline/verdict.hpp"

namespace sift::coupling {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
// Profiles are compared on this many cells of [0, h] (and the PDE solved on as many, unless the
// case gives pde.cells).
constexpr int compare_cells = 100;
// Segregation is "90%" when the index S reaches this fraction of its steady value.
constexpr double segregated_fraction = 0.9;
// The pooled eq. 9 and w_rel routes use at least this many windows after t_e.
constexpr std::size_t min_pooled = 2;
// The centre-of-mass route fits at least this many windows, until this fraction of S.
constexpr std::size_t min_rise_points = 3;
constexpr double rise_fraction = 0.5;
// The least-squares PDE fit: iterations and GSL's step, gradient and function tolerances.
constexpr std::size_t pde_fit_iterations = 40;
constexpr double pde_fit_xtol = 1e-6, pde_fit_gtol = 1e-8, pde_fit_ftol = 1e-8;
// Its starting diffusivity: Peclet number q h / D.
constexpr double pde_fit_start_peclet = 10.0;

double mean_of(std::span<const double> v) {
  return v.empty() ? nan : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// Segregation index from a normalised profile: S = 2 (com_l - com_s) / h, 0 when mixed,
// 1 when a pure large layer lies on a pure small one.
double segregation_index(std::span<const double> phi) {
  const double n = static_cast<double>(phi.size());
  double ml = 0, ms = 0, zl = 0, zs = 0;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    const double z = (static_cast<double>(i) + 0.5) / n;
    ml += phi[i];
    ms += 1 - phi[i];
    zl += z * phi[i];
    zs += z * (1 - phi[i]);
  }
  if (ml <= 0 || ms <= 0) return 0;
  return 2 * (zl / ml - zs / ms);
}

double centre_of_mass(std::span<const double> phi, double h) {
  const double n = static_cast<double>(phi.size());
  double m = 0, zm = 0;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    m += phi[i];
    zm += (static_cast<double>(i) + 0.5) / n * h * phi[i];
  }
  return m > 0 ? zm / m : nan;
}

// First time the segregation index reaches 90% of `reference`, linearly interpolated.
double time_to_90(const std::vector<double>& t, const std::vector<double>& S, double reference) {
  const double level = segregated_fraction * reference;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (S[k] >= level) {
      if (k == 0) return t[0];
      const double s = (level - S[k - 1]) / (S[k] - S[k - 1]);
      return t[k - 1] + s * (t[k] - t[k - 1]);
    }
  }
  return nan;
}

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

// Solution rows 1.. (row 0 is the initial state) resampled on `cells` centres of [0, 1].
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

struct PdeFitData {
  const Case* c;
  double h;
  const std::vector<double>* phi0;
  const std::vector<double>* times;
  const std::vector<double>* target;  // (nt x cells), rows after t_e
};

int pde_residual(const gsl_vector* x, void* data, gsl_vector* f) {
  const auto* d = static_cast<const PdeFitData*>(data);
  const double q = std::exp(gsl_vector_get(x, 0));
  const double D = std::exp(gsl_vector_get(x, 1));
  try {
    const auto sol = continuum::solve(seeded_pde(*d->c, q, D, d->h, *d->phi0, *d->times));
    const auto rows = pde_rows(sol, compare_cells);
    for (std::size_t i = 0; i < rows.size(); ++i) gsl_vector_set(f, i, rows[i] - (*d->target)[i]);
  } catch (const std::exception&) {
    return GSL_EBADFUNC;
  }
  return GSL_SUCCESS;
}

// GSL's default error handler aborts the process (a one-species run's zero Jacobian made
// gsl_multifit_nlinear_covar abort with "rank must have 0 < rank <= N"): while a fit runs, errors
// come back as status codes, which the fit checks.
class GslErrorsAsStatus {
 public:
  GslErrorsAsStatus() : old_(gsl_set_error_handler_off()) {}
  ~GslErrorsAsStatus() { gsl_set_error_handler(old_); }
  GslErrorsAsStatus(const GslErrorsAsStatus&) = delete;
  GslErrorsAsStatus& operator=(const GslErrorsAsStatus&) = delete;

 private:
  gsl_error_handler_t* old_;
};

struct GslWorkspaceFree {
  void operator()(gsl_multifit_nlinear_workspace* w) const { gsl_multifit_nlinear_free(w); }
};
struct GslMatrixFree {
  void operator()(gsl_matrix* m) const { gsl_matrix_free(m); }
};

// Nonlinear least squares of the PDE (q, D) against the DEM history, in log parameters so both
// stay positive. Starts from q0 and Pe = 10.
void fit_pde(const Case& c, double h, const std::vector<double>& phi0,
             const std::vector<double>& times, const std::vector<double>& target, double q0,
             QRoutes& out) {
  const std::size_t n = target.size(), p = 2;
  if (n <= p || !(q0 > 0)) return;
  PdeFitData data{&c, h, &phi0, &times, &target};
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = pde_residual;
  fdf.df = nullptr;  // forward differences
  fdf.n = n;
  fdf.p = p;
  fdf.params = &data;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  const GslErrorsAsStatus errors_as_status;
  const std::unique_ptr<gsl_multifit_nlinear_workspace, GslWorkspaceFree> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p));
  if (!w) return;
  double x0[2] = {std::log(q0), std::log(q0 * h / pde_fit_start_peclet)};
  gsl_vector_view xv = gsl_vector_view_array(x0, p);
  int info = 0;
  int status = gsl_multifit_nlinear_init(&xv.vector, &fdf, w.get());
  if (status == GSL_SUCCESS)
    status = gsl_multifit_nlinear_driver(pde_fit_iterations, pde_fit_xtol, pde_fit_gtol,
                                         pde_fit_ftol, nullptr, nullptr, &info, w.get());
  if (status == GSL_SUCCESS || status == GSL_EMAXITER) {
    const gsl_vector* x = gsl_multifit_nlinear_position(w.get());
    out.q_pde = std::exp(gsl_vector_get(x, 0));
    out.D_pde = std::exp(gsl_vector_get(x, 1));
    const std::unique_ptr<gsl_matrix, GslMatrixFree> covar(gsl_matrix_alloc(p, p));
    double chisq = 0;
    gsl_blas_ddot(gsl_multifit_nlinear_residual(w.get()), gsl_multifit_nlinear_residual(w.get()),
                  &chisq);
    const double s2 = chisq / static_cast<double>(n - p);
    // A rank-deficient Jacobian (the history does not depend on q or D) has no covariance.
    if (gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w.get()), 0.0, covar.get()) ==
        GSL_SUCCESS) {
      out.q_pde_se = out.q_pde * std::sqrt(s2 * gsl_matrix_get(covar.get(), 0, 0));
      out.D_pde_se = out.D_pde * std::sqrt(s2 * gsl_matrix_get(covar.get(), 1, 1));
    } else {
      out.q_pde_se = out.D_pde_se = std::numeric_limits<double>::quiet_NaN();
    }
    out.pde_fit_converged = status == GSL_SUCCESS;
  }
}

}  // namespace

std::vector<double> normalised_profile(const cg::CgFields& f, const fit::FlowDepth& d, int cells) {
  std::vector<double> out(cells, nan);
  const auto& z = f.z;
  for (int i = 0; i < cells; ++i) {
    const double zi = d.z_b + (i + 0.5) / cells * d.h();
    const auto it = std::upper_bound(z.begin(), z.end(), zi);
    const std::size_t b = std::clamp<std::size_t>(it - z.begin(), 1, z.size() - 1), a = b - 1;
    const double w = (zi - z[a]) / (z[b] - z[a]);
    auto phi = [&](std::size_t k) {
      const double rho = f.mixture.rho[k];
      return rho > 0 ? f.part[1].rho[k] / rho : 0.0;
    };
    out[i] = std::clamp((1 - w) * phi(a) + w * phi(b), 0.0, 1.0);
  }
  return out;
}

Analysis analyse(const Case& c, const std::vector<cg::CgWindowResult>& windows, double g_normal) {
  Analysis a;
  std::vector<const cg::CgWindowResult*> transient;
  for (const auto& w : windows) {
    if (w.samples == 0) continue;
    const auto fit = fit::fit_window(w.window.t0, w.window.t1, w.samples, w.mean, w.blocks,
                                     g_normal);
    if (w.window.steady) {
      a.steady = fit;
    } else {
      a.transient.push_back(fit);
      transient.push_back(&w);
    }
  }
  const std::size_t n = a.transient.size();

  // Step 1: the state of the flow.
  std::vector<double> u;
  for (const auto& f : a.transient) u.push_back(f.value.u_mean);
  const FlowStateResult flow = classify_flow(u);
  a.state = flow.state;
  a.state_reason = flow.reason;
  if (flow.state != FlowState::steady) return a;
  a.equilibrated = flow.equilibrated;
  const std::size_t e = static_cast<std::size_t>(a.equilibrated);
  auto mid = [&](std::size_t k) { return 0.5 * (a.transient[k].t0 + a.transient[k].t1); };
  a.t_e = mid(e);
  if (c.dem.n_small == 0 || c.dem.n_large == 0) {
    a.one_species = true;
    return a;
  }

  // Step 2: DEM profiles on the flow's own depth, from t_e on.
  Comparison cmp;
  std::vector<double> depths;
  for (std::size_t k = e; k < n; ++k) depths.push_back(a.transient[k].value.depth.h());
  cmp.h = mean_of(depths);
  std::vector<std::vector<double>> dem;
  std::vector<double> S_dem;
  for (std::size_t k = e; k < n; ++k) {
    dem.push_back(normalised_profile(transient[k]->mean, a.transient[k].value.depth, compare_cells));
    cmp.t.push_back(mid(k));
    S_dem.push_back(segregation_index(dem.back()));
  }
  double S_ref = S_dem.back();
  if (a.steady) {
    const auto* steady_window = &windows.back();
    for (const auto& w : windows)
      if (w.window.steady) steady_window = &w;
    S_ref = segregation_index(normalised_profile(steady_window->mean, a.steady->value.depth, compare_cells));
  }
  cmp.t90_dem = time_to_90(cmp.t, S_dem, S_ref);

  // Step 3, q without the PDE. Eq. 9 from B and c pooled over the windows between t_e and 90%
  // segregation, where the relative velocities still carry the segregation flux (at least
  // min_pooled windows); the same windows give q from w_l - w = q <phi_s>_l directly.
  {
    std::vector<const fit::SegregationFit*> use;
    for (std::size_t k = e; k < n; ++k) {
      if (std::isfinite(cmp.t90_dem) && mid(k) > cmp.t90_dem && use.size() >= min_pooled) break;
      const auto& v = a.transient[k].value;
      if (std::isfinite(v.B_num) && std::isfinite(v.c_num) && std::isfinite(v.w_rel)) use.push_back(&v);
    }
    const PooledQ pq = pooled_q(use, g_normal);
    a.q.B_pooled = pq.B;
    a.q.c_pooled = pq.c;
    a.q.q_eq9 = pq.q_eq9;
    a.q.q_wrel = pq.q_wrel;
    a.q.q_eq9_se = pq.q_eq9_se;
    a.q.q_wrel_se = pq.q_wrel_se;
  }
  // The initial rise of the large centre of mass: dz_l/dt = q phi_s0 (hyperbolic theory,
  // homogeneous start), fitted over the early windows (at least min_rise_points, until
  // rise_fraction of the segregation).
  {
    std::vector<double> t, z;
    for (std::size_t k = e; k < n; ++k) {
      if (t.size() >= min_rise_points && S_dem[k - e] > rise_fraction * S_ref) break;
      t.push_back(mid(k));
      z.push_back(a.transient[k].value.com_l);
    }
    const LineFit line = fit_line(t, z);
    const double phi_s0 = 1 - a.transient[e].value.phi_l_mean;
    a.q.q_com = line.slope / phi_s0;
    a.q.q_com_se = line.slope_se / phi_s0;
  }

  // Least-squares PDE fit; step 4, the PDE seeded with the case's q route (eq. 9 by default,
  // the seed paper's route).
  std::vector<double> times, target;
  for (std::size_t k = 1; k < cmp.t.size(); ++k) {
    times.push_back(cmp.t[k] - cmp.t[0]);
    target.insert(target.end(), dem[k].begin(), dem[k].end());
  }
  const double q_start = a.q.q_eq9 > 0 ? a.q.q_eq9 : (a.q.q_com > 0 ? a.q.q_com : 0.01);
  fit_pde(c, cmp.h, dem.front(), times, target, q_start, a.q);

  // The route the case asks for; a negative or missing q means the route predicts no upward
  // segregation, and the PDE is run with q = 0 so that the verdict says so.
  using Route = VerifyParams::QRoute;
  switch (c.verify.q_route) {
    case Route::eq9: cmp.q = a.q.q_eq9; cmp.q_source = "eq9"; break;
    case Route::wrel: cmp.q = a.q.q_wrel; cmp.q_source = "wrel"; break;
    case Route::com: cmp.q = a.q.q_com; cmp.q_source = "com"; break;
    case Route::pde_fit: cmp.q = a.q.q_pde; cmp.q_source = "pde_fit"; break;
  }
  if (!(cmp.q > 0)) cmp.q = 0;
  cmp.D = a.q.pde_fit_converged ? a.q.D_pde : 0.0;
  cmp.pde_params = seeded_pde(c, cmp.q, cmp.D, cmp.h, dem.front(), times);
  cmp.pde_solution = continuum::solve(cmp.pde_params);
  const auto& sol = cmp.pde_solution;
  const auto rows = pde_rows(sol, compare_cells);
  for (int i = 0; i < compare_cells; ++i) cmp.z.push_back((i + 0.5) / compare_cells * cmp.h);
  std::vector<double> S_pde;
  for (std::size_t k = 0; k < cmp.t.size(); ++k) {
    const std::vector<double> pde =
        k == 0 ? dem.front() : std::vector<double>(rows.begin() + (k - 1) * compare_cells,
                                                   rows.begin() + k * compare_cells);
    cmp.phi_dem.insert(cmp.phi_dem.end(), dem[k].begin(), dem[k].end());
    cmp.phi_pde.insert(cmp.phi_pde.end(), pde.begin(), pde.end());
    double l1 = 0;
    for (int i = 0; i < compare_cells; ++i) l1 += std::abs(dem[k][i] - pde[i]) / compare_cells;
    cmp.l1.push_back(l1);
    cmp.com_dem.push_back(centre_of_mass(dem[k], cmp.h));
    cmp.com_pde.push_back(centre_of_mass(pde, cmp.h));
    S_pde.push_back(segregation_index(pde));
  }
  cmp.t90_pde = time_to_90(cmp.t, S_pde, S_ref);
  cmp.mean_l1 = mean_of(std::span(cmp.l1).subspan(1));
  for (std::size_t k = 0; k < cmp.t.size(); ++k)
    cmp.max_com_error = std::max(cmp.max_com_error, std::abs(cmp.com_dem[k] - cmp.com_pde[k]) / cmp.h);
  std::vector<double> w_rel;
  for (std::size_t k = e; k < n; ++k) w_rel.push_back(a.transient[k].value.w_rel);
  cmp.mean_w_rel = mean_of(w_rel);

  cmp.rise_dem = cmp.com_dem.back() - cmp.com_dem.front();
  cmp.rise_pde = cmp.com_pde.back() - cmp.com_pde.front();

  // Step 5: the verdict.
  const Verdict v = judge({cmp.mean_l1, cmp.max_com_error, cmp.rise_dem, cmp.rise_pde}, c.verify);
  cmp.pass = v.pass;
  cmp.verdict_reason = v.reason;
  a.comparison = cmp;
  return a;
}

}  // namespace sift::coupling
