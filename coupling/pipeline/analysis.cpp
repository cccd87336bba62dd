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

namespace sift::coupling {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr int compare_cells = 100;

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
  const double level = 0.9 * reference;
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
  double x0[2] = {std::log(q0), std::log(q0 * h / 10.0)};
  gsl_vector_view xv = gsl_vector_view_array(x0, p);
  int info = 0;
  int status = gsl_multifit_nlinear_init(&xv.vector, &fdf, w.get());
  if (status == GSL_SUCCESS)
    status = gsl_multifit_nlinear_driver(40, 1e-6, 1e-8, 1e-8, nullptr, nullptr, &info, w.get());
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

std::string flow_state_name(FlowState s) {
  switch (s) {
    case FlowState::steady: return "steady";
    case FlowState::accelerating: return "accelerating";
    case FlowState::arrested: return "arrested";
  }
  return "?";
}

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
  if (n < 4) {
    a.state_reason = fmt::format("only {} transient windows with samples; need at least 4", n);
    a.state = FlowState::arrested;
    return a;
  }

  // Flow state from the mean downslope velocity: the last quarter of the windows against the
  // quarter before it.
  std::vector<double> u;
  for (const auto& f : a.transient) u.push_back(f.value.u_mean);
  const std::size_t q4 = std::max<std::size_t>(1, n / 4);
  const double u_last = mean_of(std::span(u).last(q4));
  const double u_before = mean_of(std::span(u).subspan(n - 2 * q4, q4));
  if (!(u_last > 0.05)) {
    a.state = FlowState::arrested;
    a.state_reason = fmt::format("mean velocity {:.3g} sqrt(g d_s) at the end: the flow stopped", u_last);
    return a;
  }
  if ((u_last - u_before) / u_last > 0.05) {
    a.state = FlowState::accelerating;
    a.state_reason = fmt::format(
        "mean velocity still rising: {:.3g} -> {:.3g} sqrt(g d_s) over the last windows",
        u_before, u_last);
    return a;
  }
  a.state = FlowState::steady;
  a.state_reason = fmt::format("mean velocity {:.3g} sqrt(g d_s), changing {:.1f}% at the end",
                               u_last, 100 * (u_last - u_before) / u_last);
  for (std::size_t k = 0; k < n; ++k) {
    if (u[k] >= 0.9 * u_last) {
      a.equilibrated = static_cast<int>(k);
      break;
    }
  }
  // The PDE needs a state to start from and at least two later windows to compare with.
  if (a.equilibrated < 0 || a.equilibrated + 2 >= static_cast<int>(n)) {
    a.state = FlowState::accelerating;
    a.state_reason = "the flow equilibrates too late to leave windows for the comparison";
    return a;
  }
  const std::size_t e = static_cast<std::size_t>(a.equilibrated);
  auto mid = [&](std::size_t k) { return 0.5 * (a.transient[k].t0 + a.transient[k].t1); };
  a.t_e = mid(e);
  if (c.dem.n_small == 0 || c.dem.n_large == 0) {
    a.one_species = true;
    return a;
  }

  // DEM profiles on the flow's own depth, from t_e on.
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

  // q by eq. 9 from B and c pooled over the windows between t_e and 90% segregation, where the
  // relative velocities still carry the segregation flux; the jackknife over those windows
  // gives the error. The same windows give q from w_l - w = q <phi_s>_l directly.
  {
    std::vector<const fit::SegregationFit*> use;
    for (std::size_t k = e; k < n; ++k) {
      if (std::isfinite(cmp.t90_dem) && mid(k) > cmp.t90_dem && use.size() >= 2) break;
      const auto& v = a.transient[k].value;
      if (std::isfinite(v.B_num) && std::isfinite(v.c_num) && std::isfinite(v.w_rel)) use.push_back(&v);
    }
    auto pooled = [&](std::size_t skip) {
      double bn = 0, bd = 0, cn = 0, cd = 0, w = 0, ps = 0;
      for (std::size_t k = 0; k < use.size(); ++k) {
        if (k == skip) continue;
        bn += use[k]->B_num;
        bd += use[k]->B_den;
        cn += use[k]->c_num;
        cd += use[k]->c_den;
        w += use[k]->w_rel;
        ps += use[k]->phi_s_large;
      }
      const double B = bn / bd, cc = cn / cd;
      return std::array<double, 4>{B, cc, B / cc * g_normal, w / ps};
    };
    if (!use.empty()) {
      const auto all = pooled(use.size());
      a.q.B_pooled = all[0];
      a.q.c_pooled = all[1];
      a.q.q_eq9 = all[2];
      a.q.q_wrel = all[3];
      if (use.size() >= 3) {
        const double m = static_cast<double>(use.size());
        std::vector<double> q9, qw;
        for (std::size_t k = 0; k < use.size(); ++k) {
          const auto j = pooled(k);
          q9.push_back(j[2]);
          qw.push_back(j[3]);
        }
        auto jackknife = [&](const std::vector<double>& v) {
          const double mean = mean_of(v);
          double ss = 0;
          for (double x : v) ss += (x - mean) * (x - mean);
          return std::sqrt((m - 1) / m * ss);
        };
        a.q.q_eq9_se = jackknife(q9);
        a.q.q_wrel_se = jackknife(qw);
      }
    }
  }

  // q from the initial rise of the large centre of mass: dz_l/dt = q phi_s0 (hyperbolic theory,
  // homogeneous start), fitted over the early windows (until half of the segregation).
  {
    std::vector<double> t, z;
    for (std::size_t k = e; k < n; ++k) {
      if (t.size() >= 3 && S_dem[k - e] > 0.5 * S_ref) break;
      t.push_back(mid(k));
      z.push_back(a.transient[k].value.com_l);
    }
    const double tm = mean_of(t), zm = mean_of(z);
    double stt = 0, stz = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      stt += (t[k] - tm) * (t[k] - tm);
      stz += (t[k] - tm) * (z[k] - zm);
    }
    const double slope = stt > 0 ? stz / stt : nan;
    double res = 0;
    for (std::size_t k = 0; k < t.size(); ++k) res += std::pow(z[k] - zm - slope * (t[k] - tm), 2);
    const double slope_se = t.size() > 2 ? std::sqrt(res / (t.size() - 2) / stt) : nan;
    const double phi_s0 = 1 - a.transient[e].value.phi_l_mean;
    a.q.q_com = slope / phi_s0;
    a.q.q_com_se = slope_se / phi_s0;
  }

  // Least-squares PDE fit, then the seeded PDE with the eq. 9 q (the seed paper's route).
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

  std::vector<std::string> fails;
  if (cmp.mean_l1 > c.verify.l1_max)
    fails.push_back(fmt::format("mean L1 {:.3g} > verify.l1_max {:.3g}", cmp.mean_l1, c.verify.l1_max));
  if (cmp.max_com_error > c.verify.com_max)
    fails.push_back(fmt::format("centre-of-mass error {:.3g} h > verify.com_max {:.3g}",
                                cmp.max_com_error, c.verify.com_max));
  cmp.rise_dem = cmp.com_dem.back() - cmp.com_dem.front();
  cmp.rise_pde = cmp.com_pde.back() - cmp.com_pde.front();
  const double rise_error = std::abs(cmp.rise_pde - cmp.rise_dem) / std::abs(cmp.rise_dem);
  if (!(rise_error <= c.verify.rise_max))
    fails.push_back(fmt::format("centre-of-mass rise {:.3g} (PDE) against {:.3g} (DEM): relative "
                                "error {:.2g} > verify.rise_max {:.3g}",
                                cmp.rise_pde, cmp.rise_dem, rise_error, c.verify.rise_max));
  const bool rose = cmp.rise_dem > 0;
  if (c.verify.require_rise && !rose) fails.push_back("the large particles did not rise");
  cmp.pass = fails.empty();
  if (cmp.pass) {
    cmp.verdict_reason = fmt::format("mean L1 {:.3g} <= {:.3g}, centre-of-mass error {:.3g} h <= {:.3g}",
                                     cmp.mean_l1, c.verify.l1_max, cmp.max_com_error, c.verify.com_max);
  } else {
    for (std::size_t k = 0; k < fails.size(); ++k)
      cmp.verdict_reason += (k ? "; " : "") + fails[k];
  }
  a.comparison = cmp;
  return a;
}

}  // namespace sift::coupling
