#pragma once
// The kernel is chosen once, outside every loop: with_kernel() turns the run-time choice into a
// concrete kernel type and calls f with it, so the grid loops are compiled per kernel with no
// virtual call. A kernel K is a small const value type with
//   cutoff()            support is |u| < cutoff
//   value(u)            l(u), int l du = 1
//   derivative(u)       dl/du
//   antiderivative(u)   L(u) = int_{-inf}^u l, exactly 0 below the support and 1 above it
// all in the 1D coordinate u = z - z_point of a z-profile (the area average is applied by the
// caller, see profile_grid.hpp).
#include <utility>

#include "sift/cg/kernels/gauss.hpp"
#include "sift/cg/kernels/heaviside.hpp"
#include "sift/cg/kernels/lucy.hpp"
#include "sift/cg/cg_params.hpp"

namespace sift::cg {

template <class F>
decltype(auto) with_kernel(KernelKind kind, double width, F&& f) {
  switch (kind) {
    case KernelKind::gauss: return std::forward<F>(f)(GaussKernel(width));
    case KernelKind::heaviside: return std::forward<F>(f)(HeavisideKernel(width));
    case KernelKind::lucy: break;
  }
  return std::forward<F>(f)(LucyKernel(width));
}

// Cutoff of the kernel a CgParams selects (for grid ranges and the /cg attribute "cutoff").
inline double kernel_cutoff(KernelKind kind, double width) {
  return with_kernel(kind, width, [](const auto& k) { return k.cutoff(); });
}

}  // namespace sift::cg
