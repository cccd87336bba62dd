// Replacements for the hot serial N_Vector operations. The distribution's libsundials_nvecserial
// is compiled without vectorisation: its weighted norm costs ~3.6 ns an entry against ~0.6 ns
// for the same loop here, and on the grids of the work-precision study the integrators spent
// more time in vector operations than in the right-hand side. Semantics are those of the
// serial operations (outputs may alias inputs; loops are element-wise).
#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cmath>

#include "sift/continuum/integrators/sundials_handles.hpp"

namespace sift::continuum::sundials {

namespace {

inline double* ptr(N_Vector v) { return NV_DATA_S(v); }
inline sunindextype len(N_Vector v) { return NV_LENGTH_S(v); }

void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  const double *xp = ptr(x), *yp = ptr(y);
  double* zp = ptr(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zp[i] = a * xp[i] + b * yp[i];
}
void constant(sunrealtype c, N_Vector z) { std::fill_n(ptr(z), len(z), c); }
void product(N_Vector x, N_Vector y, N_Vector z) {
  const double *xp = ptr(x), *yp = ptr(y);
  double* zp = ptr(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zp[i] = xp[i] * yp[i];
}
void divide(N_Vector x, N_Vector y, N_Vector z) {
  const double *xp = ptr(x), *yp = ptr(y);
  double* zp = ptr(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zp[i] = xp[i] / yp[i];
}
void scale(sunrealtype c, N_Vector x, N_Vector z) {
  const double* xp = ptr(x);
  double* zp = ptr(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zp[i] = c * xp[i];
}
void absolute(N_Vector x, N_Vector z) {
  const double* xp = ptr(x);
  double* zp = ptr(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zp[i] = std::abs(xp[i]);
}
void inverse(N_Vector x, N_Vector z) {
  const double* xp = ptr(x);
  double* zp = ptr(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zp[i] = 1.0 / xp[i];
}
void add_constant(N_Vector x, sunrealtype b, N_Vector z) {
  const double* xp = ptr(x);
  double* zp = ptr(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zp[i] = xp[i] + b;
}
sunrealtype max_norm(N_Vector x) {
  const double* xp = ptr(x);
  double m = 0.0;
  for (sunindextype i = 0, n = len(x); i < n; ++i) m = std::max(m, std::abs(xp[i]));
  return m;
}
sunrealtype wsqrsum(N_Vector x, N_Vector w) {
  const double *xp = ptr(x), *wp = ptr(w);
  double s = 0.0;
  for (sunindextype i = 0, n = len(x); i < n; ++i) {
    const double p = xp[i] * wp[i];
    s += p * p;
  }
  return s;
}
sunrealtype wrms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(wsqrsum(x, w) / static_cast<double>(len(x)));
}
int linear_combination(int nv, sunrealtype* c, N_Vector* X, N_Vector z) {
  double* zp = ptr(z);
  const sunindextype n = len(z);
  // z may be X[0]: start from it, then add the rest.
  const double* x0 = ptr(X[0]);
  for (sunindextype i = 0; i < n; ++i) zp[i] = c[0] * x0[i];
  for (int k = 1; k < nv; ++k) {
    const double* xk = ptr(X[k]);
    const double ck = c[k];
    for (sunindextype i = 0; i < n; ++i) zp[i] += ck * xk[i];
  }
  return 0;
}
int scale_add_multi(int nv, sunrealtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  const double* xp = ptr(x);
  const sunindextype n = len(x);
  for (int k = 0; k < nv; ++k) {
    const double* yp = ptr(Y[k]);
    double* zp = ptr(Z[k]);
    const double ak = a[k];
    for (sunindextype i = 0; i < n; ++i) zp[i] = ak * xp[i] + yp[i];
  }
  return 0;
}

}  // namespace

void use_fast_serial_ops(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvconst = constant;
  ops->nvprod = product;
  ops->nvdiv = divide;
  ops->nvscale = scale;
  ops->nvabs = absolute;
  ops->nvinv = inverse;
  ops->nvaddconst = add_constant;
  ops->nvmaxnorm = max_norm;
  ops->nvmaxnormlocal = max_norm;
  ops->nvwrmsnorm = wrms_norm;
  ops->nvwsqrsumlocal = wsqrsum;
  ops->nvlinearcombination = linear_combination;
  ops->nvscaleaddmulti = scale_add_multi;
}

}  // namespace sift::continuum::sundials
