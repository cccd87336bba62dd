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
// The starting diffusivity: Peclet number q0 h / D.
constexpr double pde_fit_start_peclet = 10.0;
// The smallest finite-difference step of the Jacobian in ln q and ln D.
constexpr double pde_fit_min_step = 1e-4;

struct PdeFitData {
  const Case* c;
  double h;
  const std::vector<double>* phi0;
  const std::vector<double>* times;
  const std::vector<double>* target;  // (nt x cells), rows after t_e
  double step;                        // of the central differences, in ln q and ln D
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

// The Jacobian by central differences with an absolute step in ln q and ln D. The residual comes
// from an adaptive solver accurate to about its rtol; GSL's own differences step by
// sqrt(machine epsilon) times |x| (here |ln q|), which moves the solution by less than that
// accuracy: the Jacobian was noise, and the fit stopped far from the answer, marked converged.
// A step of sqrt(rtol) balances truncation against that noise.
int pde_jacobian(const gsl_vector* x, void* data, gsl_matrix* J) {
  const auto* d = static_cast<const PdeFitData*>(data);
  const std::size_t n = J->size1;
  double xs[2] = {gsl_vector_get(x, 0), gsl_vector_get(x, 1)};
  gsl_vector_view xv = gsl_vector_view_array(xs, 2);
  std::vector<double> plus(n), minus(n);
  for (std::size_t j = 0; j < 2; ++j) {
    gsl_vector_view fp = gsl_vector_view_array(plus.data(), n);
    gsl_vector_view fm = gsl_vector_view_array(minus.data(), n);
    const double x_j = xs[j];
    xs[j] = x_j + d->step;
    int status = pde_residual(&xv.vector, data, &fp.vector);
    xs[j] = x_j - d->step;
    if (status == GSL_SUCCESS) status = pde_residual(&xv.vector, data, &fm.vector);
    xs[j] = x_j;
    if (status != GSL_SUCCESS) return status;
    for (std::size_t i = 0; i < n; ++i)
      gsl_matrix_set(J, i, j, (plus[i] - minus[i]) / (2.0 * d->step));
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

PdeFit fit_pde(const Case& c, double h, const std::vector<double>& phi0,
               const std::vector<double>& times, const std::vector<double>& target, double q0) {
  PdeFit out;
  const std::size_t n = target.size(), p = 2;
  if (n <= p || !(q0 > 0)) return out;
  PdeFitData data{&c, h, &phi0, &times, &target,
                  std::max(pde_fit_min_step, std::sqrt(c.pde.rtol))};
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
  double x0[2] = {std::log(q0), std::log(q0 * h / pde_fit_start_peclet)};
  gsl_vector_view xv = gsl_vector_view_array(x0, p);
  int info = 0;
  int status = gsl_multifit_nlinear_init(&xv.vector, &fdf, w.get());
  if (status == GSL_SUCCESS)
    status = gsl_multifit_nlinear_driver(pde_fit_iterations, pde_fit_xtol, pde_fit_gtol,
                                         pde_fit_ftol, nullptr, nullptr, &info, w.get());
  if (status == GSL_SUCCESS || status == GSL_EMAXITER) {
    const gsl_vector* x = gsl_multifit_nlinear_position(w.get());
    out.q = std::exp(gsl_vector_get(x, 0));
    out.D = std::exp(gsl_vector_get(x, 1));
    const std::unique_ptr<gsl_matrix, GslMatrixFree> covar(gsl_matrix_alloc(p, p));
    double chisq = 0;
    gsl_blas_ddot(gsl_multifit_nlinear_residual(w.get()), gsl_multifit_nlinear_residual(w.get()),
                  &chisq);
    const double s2 = chisq / static_cast<double>(n - p);
    // A rank-deficient Jacobian (the history does not depend on q or D) has no covariance.
    if (gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w.get()), 0.0, covar.get()) ==
        GSL_SUCCESS) {
      out.q_se = out.q * std::sqrt(s2 * gsl_matrix_get(covar.get(), 0, 0));
      out.D_se = out.D * std::sqrt(s2 * gsl_matrix_get(covar.get(), 1, 1));
    } else {
      out.q_se = out.D_se = std::numeric_limits<double>::quiet_NaN();
    }
    out.converged = status == GSL_SUCCESS;
  }
  return out;
}

}  // namespace sift::coupling
