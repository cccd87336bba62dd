#pragma once
// Move-only owners of the SUNDIALS C handles, and the one check through which every SUNDIALS
// return code passes (STYLE §7). A handle is released exactly once, in reverse order of creation
// when owners are declared in creation order (integrator memory before the linear solver it
// uses, that before its matrix, all before the context).
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include <span>
#include <string>
#include <utility>

namespace sift::continuum::sundials {

template <class T, void (*Release)(T)>
class Owner {
 public:
  Owner() = default;
  explicit Owner(T handle) : handle_(handle) {}
  Owner(const Owner&) = delete;
  Owner& operator=(const Owner&) = delete;
  Owner(Owner&& other) noexcept : handle_(std::exchange(other.handle_, nullptr)) {}
  Owner& operator=(Owner&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, nullptr);
    }
    return *this;
  }
  ~Owner() { reset(); }
  T get() const { return handle_; }
  void reset() {
    if (handle_) Release(std::exchange(handle_, nullptr));
  }

 private:
  T handle_ = nullptr;
};

namespace detail {
void free_context(SUNContext ctx);
void free_vector(N_Vector v);
void free_matrix(SUNMatrix m);
void free_linear_solver(SUNLinearSolver s);
void free_cvode(void* mem);
void free_arkstep(void* mem);
void free_erkstep(void* mem);
}  // namespace detail

using Context = Owner<SUNContext, detail::free_context>;
using Vector = Owner<N_Vector, detail::free_vector>;
using Matrix = Owner<SUNMatrix, detail::free_matrix>;
using LinearSolver = Owner<SUNLinearSolver, detail::free_linear_solver>;
using CvodeMemory = Owner<void*, detail::free_cvode>;
using ArkStepMemory = Owner<void*, detail::free_arkstep>;
using ErkStepMemory = Owner<void*, detail::free_erkstep>;

// Which package's flag names to use.
enum class Package { cvode, arkstep, erkstep, sundials };

// Throws sift::SolverError{name, t, flag, flag name} when flag < 0; returns the flag otherwise.
int check(int flag, const char* name, double t, Package package);
// Throws SolverError when a constructor returned nullptr.
template <class T>
T check_created(T handle, const char* name) {
  if (handle == nullptr) check(-1, name, 0.0, Package::sundials);
  return handle;
}

Context make_context();
// Installs vectorised versions of the hot serial vector operations in v's operation table;
// vectors cloned from v inherit them.
void use_fast_serial_ops(N_Vector v);
// A serial vector holding a copy of values, with the fast operations installed.
Vector make_vector(std::span<const double> values, SUNContext ctx);
std::span<double> data(N_Vector v);

}  // namespace sift::continuum::sundials
