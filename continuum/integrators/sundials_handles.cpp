#include "sift/continuum/integrators/sundials_handles.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cstdlib>
#include <memory>

#include "sift/error.hpp"

namespace sift::continuum::sundials {

namespace detail {
void free_context(SUNContext ctx) { SUNContext_Free(&ctx); }
void free_vector(N_Vector v) { N_VDestroy(v); }
void free_matrix(SUNMatrix m) { SUNMatDestroy(m); }
void free_linear_solver(SUNLinearSolver s) { SUNLinSolFree(s); }
void free_cvode(void* mem) { CVodeFree(&mem); }
void free_arkstep(void* mem) { ARKStepFree(&mem); }
void free_erkstep(void* mem) { ERKStepFree(&mem); }
}  // namespace detail

namespace {

std::string flag_name(int flag, Package package) {
  // The *GetReturnFlagName functions return a malloc'ed string that the caller frees.
  char* raw = nullptr;
  switch (package) {
    case Package::cvode: raw = CVodeGetReturnFlagName(flag); break;
    case Package::arkstep: raw = ARKStepGetReturnFlagName(flag); break;
    case Package::erkstep: raw = ERKStepGetReturnFlagName(flag); break;
    case Package::sundials: return flag == -1 ? "allocation failed" : "SUNDIALS error";
  }
  std::unique_ptr<char, decltype(&std::free)> owned(raw, &std::free);
  return owned ? std::string(owned.get()) : std::string("unknown flag");
}

}  // namespace

int check(int flag, const char* name, double t, Package package) {
  if (flag < 0) throw SolverError(name, t, flag, flag_name(flag, package));
  return flag;
}

Context make_context() {
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0 || ctx == nullptr)
    check(-1, "SUNContext_Create", 0.0, Package::sundials);
  return Context(ctx);
}

Vector make_vector(std::span<const double> values, SUNContext ctx) {
  Vector v(check_created(N_VNew_Serial(static_cast<sunindextype>(values.size()), ctx),
                         "N_VNew_Serial"));
  std::copy(values.begin(), values.end(), N_VGetArrayPointer(v.get()));
  use_fast_serial_ops(v.get());
  return v;
}

std::span<double> data(N_Vector v) {
  return {N_VGetArrayPointer(v), static_cast<std::size_t>(N_VGetLength(v))};
}

}  // namespace sift::continuum::sundials
