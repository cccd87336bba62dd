#include "sift/coupling/pipeline/pde_fit.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "sift/coupling/pipeline/profile_measures.hpp"
#include "sift/coupling/pipeline/seeded_pde.hpp"

namespace sift::coupling {

namespace {

// GSL's iterations and its step, gradient and function tolerances.
constexpr std::size_t pde_fit_iterations = 40;
constexpr double pde_fit_xtol = 1e-6, pde_fit_gtol = 1e-8, pde_fit_ftol = 1e-8;
// Converged means within this many standard errors of the minimum (EDM <= its square, below).
constexpr double pde_fit_edm_sigma = 0.1;
// The starting diffusivity: Peclet number q0 h / D.
constexpr double pde_fit_start_peclet = 10.0;
// The start's bounded parameter x stays within +-this (sin 1.4 = 0.985, inside the bounds).
constexpr double pde_fit_start_inside = 1.4;
// The residual of a trial step whose PDE solve failed: above any profile difference.
constexpr double pde_fit_failed_residual = 10.0;
// The smallest finite-difference step of the Jacobian in ln q and ln D.
constexpr double pde_fit_min_step = 1e-4;

// The fit's parameters are bounded: ln q and ln D each within a box, reached through MINUIT's
// sine map, ln p = lo + (hi - lo) (1 + sin x) / 2, so that GSL's unconstrained steps stay in it.
// Without bounds a start whose history barely moves (q0 from a route with a near-zero B) made the
// first Gauss-Newton step go to q ~ 1e8: a solve that runs to its step limit, which GSL's driver
// retried 40 times (9 minutes of the quick case).
struct LogBox {
  double lo, hi;
  double value(double x) const { return lo + 0.5 * (hi - lo) * (1.0 + std::sin(x)); }
  double slope(double x) const { return 0.5 * (hi - lo) * std::cos(x); }  // d value / dx
  double inverse(double v) const {
    return std::asin(std::clamp(2.0 * (v - lo) / (hi - lo) - 1.0, -1.0, 1.0));
  }
};

struct PdeFitData {
  const Case* c;
  double h;
  const std::vector<double>* phi0;
  const std::vector<double>* times;
  const std::vector<double>* target;  // (nt x cells), rows after t_e
  LogBox ln_q, ln_D;
  double step;                        // of the central differences, in ln q and ln D
  int solves = 0;
  Progress* progress = nullptr;
};

// The residual at x; false where the PDE solve fails (a solver error, its step limit).
bool evaluate(const gsl_vector* x, PdeFitData* d, gsl_vector* f) {
  const double q = std::exp(d->ln_q.value(gsl_vector_get(x, 0)));
  const double D = std::exp(d->ln_D.value(gsl_vector_get(x, 1)));
  ++d->solves;
  if (d->progress) d->progress->update(d->solves);
  try {
    const auto sol = continuum::solve(seeded_pde(*d->c, q, D, d->h, *d->phi0, *d->times));
    const auto rows = pde_rows(sol, compare_cells);
    for (std::size_t i = 0; i < rows.size(); ++i) gsl_vector_set(f, i, rows[i] - (*d->target)[i]);
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

// GSL's residual. A trial step whose solve fails gets a residual larger than any profile's
// (phi differences lie in [-1, 1]), so the trust region rejects it and shrinks: GSL itself stops
// at a failed residual and would lose the fit's position.
int pde_residual(const gsl_vector* x, void* data, gsl_vector* f) {
  if (!evaluate(x, static_cast<PdeFitData*>(data), f))
    gsl_vector_set_all(f, pde_fit_failed_residual);
  return GSL_SUCCESS;
}

// The Jacobian by central differences with an absolute step in ln q and ln D. The residual comes
// from an adaptive solver accurate to about its rtol; GSL's own differences step by
// sqrt(machine epsilon) times |x| (here |ln q|), which moves the solution by less than that
// accuracy: the Jacobian was noise, and the fit stopped far from the answer, marked converged.
// A step of sqrt(rtol) balances truncation against that noise. The derivative in ln p is then
// carried to the bounded parameter x by the box's slope (zero at a bound, where that parameter
// freezes).
int pde_jacobian(const gsl_vector* x, void* data, gsl_matrix* J) {
  auto* d = static_cast<PdeFitData*>(data);
  const std::size_t n = J->size1;
  const LogBox* box[2] = {&d->ln_q, &d->ln_D};
  double xs[2] = {gsl_vector_get(x, 0), gsl_vector_get(x, 1)};
  gsl_vector_view xv = gsl_vector_view_array(xs, 2);
  std::vector<double> plus(n), minus(n);
  for (std::size_t j = 0; j < 2; ++j) {
    gsl_vector_view fp = gsl_vector_view_array(plus.data(), n);
    gsl_vector_view fm = gsl_vector_view_array(minus.data(), n);
    const double x_j = xs[j];
    const double v = box[j]->value(x_j);
    const double v_plus = std::min(v + d->step, box[j]->hi);
    const double v_minus = std::max(v - d->step, box[j]->lo);
    xs[j] = box[j]->inverse(v_plus);
    bool ok = evaluate(&xv.vector, d, &fp.vector);
    xs[j] = box[j]->inverse(v_minus);
    ok = ok && evaluate(&xv.vector, d, &fm.vector);
    xs[j] = x_j;
    if (!ok) return GSL_EBADFUNC;
    const double scale = box[j]->slope(x_j) / (v_plus - v_minus);
    for (std::size_t i = 0; i < n; ++i) gsl_matrix_set(J, i, j, (plus[i] - minus[i]) * scale);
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

}  // namespace

int max_pde_fit_solves() { return 5 + static_cast<int>(pde_fit_iterations) * (4 + 16); }

PdeFit fit_pde(const Case& c, double h, const std::vector<double>& phi0,
               const std::vector<double>& times, const std::vector<double>& target, double q0,
               Progress* progress) {
  PdeFit out;
  const std::size_t n = target.size(), p = 2;
  if (n <= p || !(q0 > 0) || times.empty() || !(times.front() > 0)) return out;
  // What the history can tell apart: a q that segregates the depth within a twentieth of the
  // first interval, or that moves it by less than 1e-3 h in the whole history, is at the edge of
  // what it resolves; likewise a D that mixes the depth within that twentieth, or spreads by
  // less than 1e-3 h over the history.
  const double t1 = times.front(), T = times.back();
  const LogBox ln_q{std::log(1e-3 * h / T), std::log(20.0 * h / t1)};
  const LogBox ln_D{std::log(1e-6 * h * h / T), std::log(20.0 * h * h / t1)};
  PdeFitData data{&c, h, &phi0, &times, &target, ln_q, ln_D,
                  std::max(pde_fit_min_step, std::sqrt(c.pde.rtol)), 0, progress};
  // Shown because a fine pde.cells grid makes each solve slow (100 000 cells: minutes in all);
  // the count is an upper bound, and so is the ETA.
  if (progress) progress->begin("pde fit", 0, max_pde_fit_solves(), " PDE solves");
  struct Finish {
    Progress* p;
    ~Finish() { if (p) p->finish_at_last(); }
  } finish{progress};
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = pde_residual;
  fdf.df = pde_jacobian;
  fdf.n = n;
  fdf.p = p;
  fdf.params = &data;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  const GslErrorsAsStatus errors_as_status;
  const std::unique_ptr<gsl_multifit_nlinear_workspace, GslWorkspaceFree> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p));
  if (!w) return out;
  // A start inside the bounds (at a bound the map's slope, and so the Jacobian, is zero).
  const auto start = [](const LogBox& box, double v) {
    return std::clamp(box.inverse(v), -pde_fit_start_inside, pde_fit_start_inside);
  };
  double x0[2] = {start(ln_q, std::log(q0)), start(ln_D, std::log(q0 * h / pde_fit_start_peclet))};
  gsl_vector_view xv = gsl_vector_view_array(x0, p);
  // GSL's driver goes on after an iteration that failed (it overwrites the status with its
  // convergence test) and retries the same trial step; this loop stops instead. A failed
  // Jacobian (at an accepted position, whose residual is valid) keeps that position, unconverged.
  if (gsl_multifit_nlinear_init(&xv.vector, &fdf, w.get()) != GSL_SUCCESS) {
    out.pde_solves = data.solves;
    return out;  // no valid start: nothing fitted
  }
  bool converged = false, failed = false;
  for (std::size_t it = 0; it < pde_fit_iterations; ++it) {
    const int status = gsl_multifit_nlinear_iterate(w.get());
    // GSL_ENOPROG: no trial step lowered the cost; the distance to the minimum (below) says
    // whether that is because the fit is there.
    const bool stuck = status == GSL_ENOPROG;
    if (status != GSL_SUCCESS && !stuck) {
      failed = true;
      break;
    }
    int info = 0;
    converged = gsl_multifit_nlinear_test(pde_fit_xtol, pde_fit_gtol, pde_fit_ftol, &info,
                                          w.get()) == GSL_SUCCESS;
    if (converged || stuck) break;
  }
  out.pde_solves = data.solves;
  const gsl_vector* x = gsl_multifit_nlinear_position(w.get());
  const double xq = gsl_vector_get(x, 0), xD = gsl_vector_get(x, 1);
  const double lq = ln_q.value(xq), lD = ln_D.value(xD);
  out.q = std::exp(lq);
  out.D = std::exp(lD);
  // A bound is where the history stops telling q or D apart: no minimum there, and no error.
  // (Within 0.05% of the box's range from an edge, where the map's slope is below 0.045.)
  constexpr double near_edge = 0.999;
  out.at_bound = std::abs(std::sin(xq)) > near_edge || std::abs(std::sin(xD)) > near_edge;
  const std::unique_ptr<gsl_matrix, GslMatrixFree> covar(gsl_matrix_alloc(p, p));
  double chisq = 0;
  gsl_blas_ddot(gsl_multifit_nlinear_residual(w.get()), gsl_multifit_nlinear_residual(w.get()),
                &chisq);
  const double s2 = chisq / static_cast<double>(n - p);
  // A rank-deficient Jacobian (the history does not depend on q or D) has no covariance. The
  // errors in x carry to ln q and ln D by the box's slope, and to q and D by q and D.
  const gsl_matrix* J = gsl_multifit_nlinear_jac(w.get());
  const bool have_covar = !out.at_bound && !failed &&
                          gsl_multifit_nlinear_covar(J, 0.0, covar.get()) == GSL_SUCCESS;
  if (have_covar) {
    out.q_se = out.q * std::abs(ln_q.slope(xq)) * std::sqrt(s2 * gsl_matrix_get(covar.get(), 0, 0));
    out.D_se = out.D * std::abs(ln_D.slope(xD)) * std::sqrt(s2 * gsl_matrix_get(covar.get(), 1, 1));
  }
  // The estimated distance to the minimum (MINUIT's EDM): the Gauss-Newton step from here,
  // -(J^T J)^-1 J^T f, squared in units of the error ellipse, g^T (J^T J)^-1 g / s^2 with
  // g = J^T f. The fit is converged when that is within pde_fit_edm_sigma of a standard error,
  // whichever way GSL stopped: its step test also passes on a plateau far from the minimum
  // (18-96 error units, found in review), and its gradient test fails at the minimum on the
  // solver's noise (the quick case on 200 cells: unconverged 2.5e-8 of chi^2 from it, and the
  // verdict's PDE lost D). A history without noise has errors of almost 0 and so any EDM: there
  // the fit is converged when that step, in ln q and ln D, is below what the solver resolves (a
  // hundredth of the Jacobian's difference step).
  bool resolved = false;
  if (have_covar) {
    double g[2] = {0.0, 0.0};
    gsl_vector_view gv = gsl_vector_view_array(g, p);
    gsl_blas_dgemv(CblasTrans, 1.0, J, gsl_multifit_nlinear_residual(w.get()), 0.0, &gv.vector);
    double quad = 0.0, dx[2] = {0.0, 0.0};
    for (std::size_t r = 0; r < p; ++r)
      for (std::size_t k = 0; k < p; ++k) {
        quad += g[r] * gsl_matrix_get(covar.get(), r, k) * g[k];
        dx[r] += gsl_matrix_get(covar.get(), r, k) * g[k];
      }
    out.edm = s2 > 0 ? quad / s2 : HUGE_VAL;
    resolved = std::max(std::abs(ln_q.slope(xq) * dx[0]), std::abs(ln_D.slope(xD) * dx[1])) <
               0.01 * data.step;
  }
  converged = !failed && (out.edm <= pde_fit_edm_sigma * pde_fit_edm_sigma || resolved);
  out.converged = converged && !failed && !out.at_bound;
  return out;
}

}  // namespace sift::coupling
