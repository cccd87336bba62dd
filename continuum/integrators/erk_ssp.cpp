#include <cstdio>  // arkode_butcher.h uses FILE without including it

#include <arkode/arkode_butcher.h>
#include <arkode/arkode_erkstep.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "rhs_adapter.hpp"
#include "sift/continuum/integrators/time_integrators.hpp"

namespace sift::continuum {

namespace {

void free_table(ARKodeButcherTable table) { ARKodeButcherTable_Free(table); }
using ButcherTable = sundials::Owner<ARKodeButcherTable, free_table>;

// SSPRK(3,3) of Shu & Osher (1988) in Butcher form, SSP coefficient 1. Its embedded method
// (b = 1/2, 1/2, 0: Heun, SSPRK(2,2)) only matters to ARKODE's bookkeeping at a fixed step.
ButcherTable make_ssprk33() {
  sunrealtype c[3] = {0.0, 1.0, 0.5};
  sunrealtype A[9] = {0.0, 0.0, 0.0,  //
                            1.0, 0.0, 0.0,  //
                            0.25, 0.25, 0.0};
  sunrealtype b[3] = {1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0};
  sunrealtype d[3] = {0.5, 0.5, 0.0};
  return ButcherTable(sundials::check_created(ARKodeButcherTable_Create(3, 3, 2, c, A, b, d),
                                              "ARKodeButcherTable_Create"));
}

void silent_error_handler(int, const char*, const char*, char*, void*) {}

}  // namespace

double erk_ssp_step(const SegregationRhs& rhs, double cfl) {
  if (!(cfl > 0.0 && cfl <= 1.0)) throw std::invalid_argument("pde: cfl must lie in (0, 1]");
  // |F'(phi)| = |q| |1 - 2 phi| <= |q|. Forward Euler with the reconstructed Godunov fluxes is
  // bounded for |q| dt/dz <= 1/2 and explicit diffusion for D dt/dz^2 <= 1/2; with both present
  // the two fractions must add up to at most one, hence the sum of the rates below.
  const double dz = rhs.grid().dz();
  const double rate = 2.0 * rhs.max_abs_q() / dz + 2.0 * rhs.max_D() / (dz * dz);
  if (rate == 0.0) return std::numeric_limits<double>::infinity();
  return 2.0 * cfl / rate;
}

IntegrationStats integrate_erk_ssp(const SegregationRhs& rhs, double cfl,
                                   std::span<const double> phi0,
                                   std::span<const double> output_times,
                                   const OutputFn& on_output) {
  using namespace sundials;
  RhsAdapter adapter(rhs);
  const double dt = erk_ssp_step(rhs, cfl);
  if (!std::isfinite(dt)) {  // q = D = 0: nothing moves
    for (double t_out : output_times) on_output(t_out, phi0);
    return {};
  }

  Context ctx = make_context();
  Vector y = make_vector(phi0, ctx.get());
  ErkStepMemory mem(
      check_created(ERKStepCreate(rhs_callback<Part::full>, 0.0, y.get(), ctx.get()), "ERKStepCreate"));
  void* erk = mem.get();
  constexpr auto P = Package::erkstep;
  ButcherTable table = make_ssprk33();
  check(ERKStepSetTable(erk, table.get()), "ERKStepSetTable", 0.0, P);
  check(ERKStepSetUserData(erk, &adapter), "ERKStepSetUserData", 0.0, P);
  check(ERKStepSetErrHandlerFn(erk, silent_error_handler, nullptr), "ERKStepSetErrHandlerFn", 0.0, P);
  check(ERKStepSetFixedStep(erk, dt), "ERKStepSetFixedStep", 0.0, P);

  double t_previous = 0.0;
  for (double t_out : output_times) {
    const double steps_needed = std::ceil((t_out - t_previous) / dt) + 10.0;
    check(ERKStepSetMaxNumSteps(erk, static_cast<long>(std::min(steps_needed, 1e15))),
          "ERKStepSetMaxNumSteps", t_out, P);
    check(ERKStepSetStopTime(erk, t_out), "ERKStepSetStopTime", t_out, P);
    evolve_to_output(t_out, "ERKStepEvolve", P, adapter, y.get(),
                     [&](sunrealtype* t_reached) {
                       return ERKStepEvolve(erk, t_out, y.get(), t_reached, ARK_NORMAL);
                     },
                     on_output);
    t_previous = t_out;
  }
  IntegrationStats stats;
  long steps = 0;
  check(ERKStepGetNumSteps(erk, &steps), "ERKStepGetNumSteps", 0.0, P);
  stats.steps = steps;
  stats.rhs_evaluations = adapter.evaluations;
  return stats;
}

}  // namespace sift::continuum
