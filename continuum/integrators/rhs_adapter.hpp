#pragma once
// Binds SegregationRhs to the C callbacks of CVODE and ARKODE. A callback never lets an
// exception cross the C code: it stores it, returns -1 (unrecoverable) and the integrator
// rethrows it once the solver has returned.
#include <sundials/sundials_nvector.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <vector>

#include "sift/continuum/integrators/sundials_handles.hpp"
#include "sift/error.hpp"
#include "sift/continuum/schemes/segregation_rhs.hpp"

namespace sift::continuum::sundials {

struct RhsAdapter {
  RhsAdapter(const SegregationRhs& r, double rt = 1e-6, double at = 1e-9)
      : rhs(&r), rtol(rt), atol(at) {}
  const SegregationRhs* rhs = nullptr;
  long evaluations = 0;
  std::exception_ptr error;
  double rtol, atol;
  std::vector<double> jacobian_scratch;  // face derivatives for the BDF Jacobian

  void rethrow_if_failed() const {
    if (error) std::rethrow_exception(error);
  }
};

enum class Part { full, segregation, diffusion };

template <Part P>
int rhs_callback(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
  auto* adapter = static_cast<RhsAdapter*>(user_data);
  try {
    ++adapter->evaluations;
    const auto phi = data(y);
    const auto out = data(ydot);
    if constexpr (P == Part::full) (*adapter->rhs)(phi, out);
    else if constexpr (P == Part::segregation) adapter->rhs->segregation(phi, out);
    else adapter->rhs->diffusion(phi, out);
    return 0;
  } catch (...) {
    adapter->error = std::current_exception();
    return -1;
  }
}

// The solvers step exactly onto their stop time (to within a few ulps of rounding in t).
inline void require_stop_time_reached(double t_reached, double t_out, const char* name) {
  if (std::abs(t_reached - t_out) > 8.0 * 2.2e-16 * std::max(1.0, std::abs(t_out)))
    throw SolverError(name, t_reached, 0, "stop time not reached");
}

// One output of any integrator: evolve(&t_reached) runs the solver to t_out (its stop time
// already set); then the callbacks' exception (if any) is rethrown, the flag checked, the output
// time required exactly, and the state reported.
template <class Evolve, class Output>
void evolve_to_output(double t_out, const char* name, Package package, const RhsAdapter& adapter,
                      N_Vector y, Evolve evolve, const Output& on_output) {
  sunrealtype t_reached = 0.0;
  const int flag = evolve(&t_reached);
  adapter.rethrow_if_failed();
  check(flag, name, t_reached, package);
  require_stop_time_reached(t_reached, t_out, name);
  on_output(t_out, data(y));
}

// Error weights 1 / (rtol min(|phi|, |1 - phi|) + atol): the equation is symmetric under
// phi^l <-> phi^s (with z -> h - z), so a nearly pure large region (phi -> 1) is controlled as
// tightly as a nearly pure small one. With the usual rtol |phi| weight BDF overshot 1 by
// ~1e-8 in pure large layers.
inline int symmetric_error_weights(N_Vector y, N_Vector ewt, void* user_data) {
  const auto* adapter = static_cast<const RhsAdapter*>(user_data);
  const auto phi = data(y);
  const auto w = data(ewt);
  for (std::size_t i = 0; i < phi.size(); ++i) {
    const double distance = std::min(std::abs(phi[i]), std::abs(1.0 - phi[i]));
    w[i] = 1.0 / (adapter->rtol * distance + adapter->atol);
  }
  return 0;
}

}  // namespace sift::continuum::sundials
