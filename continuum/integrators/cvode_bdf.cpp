#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include <vector>

#include <cvode/cvode_ls.h>

#include "rhs_adapter.hpp"
#include "sift/continuum/integrators/band_lu_solver.hpp"
#include "sift/continuum/integrators/time_integrators.hpp"

namespace sift::continuum {

namespace {

// J(i, k) from the face derivatives: face j adds -dG_j/dz to cell j-1 and +dG_j/dz to cell j.
// Only the band's entries are touched: a face's stencil lies within the scheme's bandwidth.
int band_jacobian(sunrealtype, N_Vector y, N_Vector, SUNMatrix J, void* user_data, N_Vector,
                  N_Vector, N_Vector) {
  auto* adapter = static_cast<sundials::RhsAdapter*>(user_data);
  try {
    const SegregationRhs& rhs = *adapter->rhs;
    auto& dG = adapter->jacobian_scratch;
    rhs.face_flux_jacobian(sundials::data(y), dG);
    SUNMatZero(J);
    const int n = rhs.cells();
    const double inv_dz = 1.0 / rhs.grid().dz();
    constexpr int W = SegregationRhs::stencil_width, O = SegregationRhs::stencil_offset;
    for (int j = 1; j < n; ++j) {
      for (int m = 0; m < W; ++m) {
        const double g = dG[W * j + m];
        if (g == 0.0) continue;
        const int k = j - O + m;
        SM_ELEMENT_B(J, j - 1, k) -= g * inv_dz;
        SM_ELEMENT_B(J, j, k) += g * inv_dz;
      }
    }
    return 0;
  } catch (...) {
    adapter->error = std::current_exception();
    return -1;
  }
}

void silent_error_handler(int, const char*, const char*, char*, void*) {}

}  // namespace

IntegrationStats integrate_cvode(const SegregationRhs& rhs, double rtol, double atol,
                                 std::span<const double> phi0,
                                 std::span<const double> output_times, const OutputFn& on_output) {
  using namespace sundials;
  const auto n = static_cast<sunindextype>(rhs.cells());
  const auto band = static_cast<sunindextype>(rhs.bandwidth());
  RhsAdapter adapter(rhs, rtol, atol);

  Context ctx = make_context();
  Vector y = make_vector(phi0, ctx.get());
  CvodeMemory mem(check_created(CVodeCreate(CV_BDF, ctx.get()), "CVodeCreate"));
  void* cv = mem.get();
  check(CVodeInit(cv, rhs_callback<Part::full>, 0.0, y.get()), "CVodeInit", 0.0, Package::cvode);
  check(CVodeWFtolerances(cv, symmetric_error_weights), "CVodeWFtolerances", 0.0, Package::cvode);
  check(CVodeSetUserData(cv, &adapter), "CVodeSetUserData", 0.0, Package::cvode);
  // Failures reach the caller as SolverError; SUNDIALS need not print them as well.
  check(CVodeSetErrHandlerFn(cv, silent_error_handler, nullptr), "CVodeSetErrHandlerFn", 0.0,
        Package::cvode);
  check(CVodeSetMaxNumSteps(cv, 1000000), "CVodeSetMaxNumSteps", 0.0, Package::cvode);
  // Newton is stopped at 1e-3 (not 0.1) of the local error tolerance: near the steady state the
  // step grows large and the unconverged Newton residual, not the truncation error, would set
  // the error; the extra iterations are cheap next to the steps they save.
  check(CVodeSetNonlinConvCoef(cv, 1e-3), "CVodeSetNonlinConvCoef", 0.0, Package::cvode);
  Matrix A(check_created(SUNBandMatrix(n, band, band, ctx.get()), "SUNBandMatrix"));
  LinearSolver solver = make_band_lu_solver(n, ctx.get());
  check(CVodeSetLinearSolver(cv, solver.get(), A.get()), "CVodeSetLinearSolver", 0.0,
        Package::cvode);
  // Banded difference quotients taken face by face (SegregationRhs::face_flux_jacobian), not
  // CVODE's column DQ: its increments scale with 1/ewt and become ~atol where phi ~ 0, which
  // made the Jacobian's column sums, and so the mass, wrong by ~1e-9.
  check(CVodeSetJacFn(cv, band_jacobian), "CVodeSetJacFn", 0.0, Package::cvode);

  for (double t_out : output_times) {
    check(CVodeSetStopTime(cv, t_out), "CVodeSetStopTime", t_out, Package::cvode);
    evolve_to_output(t_out, "CVode", Package::cvode, adapter, y.get(),
                     [&](sunrealtype* t_reached) {
                       return CVode(cv, t_out, y.get(), t_reached, CV_NORMAL);
                     },
                     on_output);
  }
  IntegrationStats stats;
  long steps = 0;
  check(CVodeGetNumSteps(cv, &steps), "CVodeGetNumSteps", 0.0, Package::cvode);
  stats.steps = steps;
  stats.rhs_evaluations = adapter.evaluations;
  return stats;
}

}  // namespace sift::continuum
