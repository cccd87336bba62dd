#include <arkode/arkode_arkstep.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include "rhs_adapter.hpp"
#include "sift/continuum/integrators/band_lu_solver.hpp"
#include "sift/continuum/integrators/time_integrators.hpp"

namespace sift::continuum {

namespace {

// The diffusion operator is linear and time independent: its tridiagonal matrix is exact.
int diffusion_jacobian(sunrealtype, N_Vector, N_Vector, SUNMatrix J, void* user_data, N_Vector,
                       N_Vector, N_Vector) {
  const auto& rhs = *static_cast<sundials::RhsAdapter*>(user_data)->rhs;
  const int n = rhs.cells();
  for (int i = 0; i < n; ++i) {
    if (i > 0) SM_ELEMENT_B(J, i, i - 1) = rhs.diffusion_lower(i);
    SM_ELEMENT_B(J, i, i) = rhs.diffusion_diagonal(i);
    if (i + 1 < n) SM_ELEMENT_B(J, i, i + 1) = rhs.diffusion_upper(i);
  }
  return 0;
}

void silent_error_handler(int, const char*, const char*, char*, void*) {}

}  // namespace

IntegrationStats integrate_arkode_imex(const SegregationRhs& rhs, double rtol, double atol,
                                       std::span<const double> phi0,
                                       std::span<const double> output_times,
                                       const OutputFn& on_output) {
  using namespace sundials;
  const auto n = static_cast<sunindextype>(rhs.cells());
  RhsAdapter adapter(rhs, rtol, atol);

  Context ctx = make_context();
  Vector y = make_vector(phi0, ctx.get());
  ArkStepMemory mem(check_created(
      ARKStepCreate(rhs_callback<Part::segregation>, rhs_callback<Part::diffusion>, 0.0, y.get(),
                    ctx.get()),
      "ARKStepCreate"));
  void* ark = mem.get();
  constexpr auto P = Package::arkstep;
  check(ARKStepWFtolerances(ark, symmetric_error_weights), "ARKStepWFtolerances", 0.0, P);
  check(ARKStepSetUserData(ark, &adapter), "ARKStepSetUserData", 0.0, P);
  check(ARKStepSetErrHandlerFn(ark, silent_error_handler, nullptr), "ARKStepSetErrHandlerFn", 0.0, P);
  check(ARKStepSetMaxNumSteps(ark, 1000000), "ARKStepSetMaxNumSteps", 0.0, P);
  Matrix A(check_created(SUNBandMatrix(n, 1, 1, ctx.get()), "SUNBandMatrix"));
  LinearSolver solver = make_band_lu_solver(n, ctx.get());
  check(ARKStepSetLinearSolver(ark, solver.get(), A.get()), "ARKStepSetLinearSolver", 0.0, P);
  check(ARKStepSetJacFn(ark, diffusion_jacobian), "ARKStepSetJacFn", 0.0, P);
  // Linear implicit part with a constant Jacobian: one Newton iteration solves each stage.
  check(ARKStepSetLinear(ark, 0), "ARKStepSetLinear", 0.0, P);

  for (double t_out : output_times) {
    check(ARKStepSetStopTime(ark, t_out), "ARKStepSetStopTime", t_out, P);
    evolve_to_output(t_out, "ARKStepEvolve", P, adapter, y.get(),
                     [&](sunrealtype* t_reached) {
                       return ARKStepEvolve(ark, t_out, y.get(), t_reached, ARK_NORMAL);
                     },
                     on_output);
  }
  IntegrationStats stats;
  long steps = 0;
  check(ARKStepGetNumSteps(ark, &steps), "ARKStepGetNumSteps", 0.0, P);
  stats.steps = steps;
  stats.rhs_evaluations = adapter.evaluations;
  return stats;
}

}  // namespace sift::continuum
