#pragma once
// The three SUNDIALS time integrators of the semi-discrete segregation equation. Each advances
// phi from t = 0 through the ascending output_times, stopping exactly at each (the solver's stop
// time is set to it, so no output is interpolated across a step), and calls on_output there.
//   cvode      CVODE BDF (orders 1-5), Newton with a banded Jacobian from CVODE's banded
//              difference quotients (half-bandwidth from the scheme): diffusion-dominated cases.
//   arkode     ARKStep additive Runge-Kutta IMEX: segregation explicit, diffusion implicit with
//              its exact tridiagonal Jacobian and the band solver.
//   erk        ERKStep with the 3-stage SSP Runge-Kutta method of Shu & Osher (1988) at the
//              fixed step cfl * min(dz / max|q|, dz^2 / (2 max D)): strong-stability preserving,
//              so boundedness of the forward-Euler step carries over (D = 0 shocks).
#include <functional>
#include <span>
#include <string>

#include "sift/continuum/schemes/segregation_rhs.hpp"

namespace sift::continuum {

struct IntegrationStats {
  long rhs_evaluations = 0;  // calls of the right-hand side (either part for IMEX)
  long steps = 0;
};

using OutputFn = std::function<void(double t, std::span<const double> phi)>;

IntegrationStats integrate_cvode(const SegregationRhs& rhs, double rtol, double atol,
                                 std::span<const double> phi0,
                                 std::span<const double> output_times, const OutputFn& on_output);

IntegrationStats integrate_arkode_imex(const SegregationRhs& rhs, double rtol, double atol,
                                       std::span<const double> phi0,
                                       std::span<const double> output_times,
                                       const OutputFn& on_output);

IntegrationStats integrate_erk_ssp(const SegregationRhs& rhs, double cfl,
                                   std::span<const double> phi0,
                                   std::span<const double> output_times,
                                   const OutputFn& on_output);

// The fixed step integrate_erk_ssp takes.
double erk_ssp_step(const SegregationRhs& rhs, double cfl);

}  // namespace sift::continuum
