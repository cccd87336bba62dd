#include "sift/coupling/pipeline/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "sift/continuum/profile_tools.hpp"
#include "sift/coupling/pipeline/pde_fit.hpp"
#include "sift/coupling/pipeline/profile_measures.hpp"
#include "sift/coupling/pipeline/q_routes.hpp"
#include "sift/coupling/pipeline/seeded_comparison.hpp"
#include "sift/coupling/pipeline/verdict.hpp"

namespace sift::coupling {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
// The pooled eq. 9 and w_rel routes use at least this many windows after t_e.
constexpr std::size_t min_pooled = 2;
// The centre-of-mass route fits at least this many windows, until this fraction of S.
constexpr std::size_t min_rise_points = 3;
constexpr double rise_fraction = 0.5;

// The PDE fit starts from the best-determined positive route (smallest relative error): eq. 9 by
// default, but where B is near zero (the quick case: q_eq9 = 5e-4 +- 0.03) its q barely moves
// the PDE and is no start at all. A route without an error counts as 100% uncertain, so it
// beats a route consistent with zero.
double pde_fit_start(const QRoutes& q) {
  double best = 0.01, best_rel = std::numeric_limits<double>::infinity();
  for (const auto& [value, se] : {std::pair{q.q_eq9, q.q_eq9_se}, std::pair{q.q_wrel, q.q_wrel_se},
                                  std::pair{q.q_com, q.q_com_se}}) {
    const double rel = std::isfinite(se) ? se / value : 1.0;
    if (value > 0 && std::isfinite(value) && rel < best_rel) {
      best = value;
      best_rel = rel;
    }
  }
  return best;
}

}  // namespace

// Linear interpolation written out rather than GSL's: the flow's [z_b, z_s] may reach past the
// profile grid's outer nodes, where this extrapolates (and clamps phi to [0, 1]) and gsl_interp
// refuses the point.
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

Analysis analyse(const Case& c, const std::vector<cg::CgWindowResult>& windows, double g_normal,
                 Progress* progress) {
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
  const FlowStateResult flow = classify_flow(u, c.units);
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
  const PdeFit pf = fit_pde(c, cmp.h, dem.front(), times, target, pde_fit_start(a.q), progress);
  a.q.q_pde = pf.q;
  a.q.D_pde = pf.D;
  a.q.q_pde_se = pf.q_se;
  a.q.D_pde_se = pf.D_se;
  a.q.pde_fit_converged = pf.converged;
  a.q.pde_fit_at_bound = pf.at_bound;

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
  // The case fixes what it gives (DESIGN §6); the routes and the fit are reported all the same.
  const CaseFixes fixed = pde_fixed_by_case(c);
  // With a profile file, compare_seeded uses the profile; the summary shows its largest value
  // on [0, pde.depth], where the PDE runs (profile files need pde.depth): points beyond it are
  // no part of the solve.
  auto largest = [&](const continuum::Profile& prof) {
    return prof.empty() ? 0.0 : continuum::max_on(prof, 0.0, c.pde.h);
  };
  if (fixed.q) {
    cmp.q = c.pde.q_profile.empty() ? c.pde.q : largest(c.pde.q_profile);
    cmp.q_source = c.pde.q_profile.empty() ? "case" : "case_profile_max";
  }
  if (fixed.D) cmp.D = c.pde.D_profile.empty() ? c.pde.D : largest(c.pde.D_profile);
  Comparison seeded = compare_seeded(c, cmp.q, cmp.D, cmp.h, cmp.t, dem, S_ref);
  seeded.q_source = cmp.q_source;
  seeded.t90_dem = cmp.t90_dem;
  cmp = std::move(seeded);
  std::vector<double> w_rel;
  for (std::size_t k = e; k < n; ++k) w_rel.push_back(a.transient[k].value.w_rel);
  cmp.mean_w_rel = mean_of(w_rel);

  // Step 5: the verdict.
  const Verdict v = judge({cmp.mean_l1, cmp.max_com_error, cmp.rise_dem, cmp.rise_pde}, c.verify, c.units);
  cmp.pass = v.pass;
  cmp.verdict_reason = v.reason;
  a.comparison = cmp;
  return a;
}

}  // namespace sift::coupling
