#include "sift/continuum/integrators/band_lu_solver.hpp"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_band.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <vector>

namespace sift::continuum::sundials {

namespace {

struct BandLu {
  std::vector<sunindextype> pivot;
  std::vector<double> inverse_diagonal;  // 1 / U(k, k): no division in the solves
  sunindextype upper = 0;  // upper bandwidth of U: mu without row swaps, mu + ml with them
  sunindextype last_flag = 0;
};

BandLu& content(SUNLinearSolver S) { return *static_cast<BandLu*>(S->content); }

SUNLinearSolver_Type get_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID get_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
sunindextype last_flag(SUNLinearSolver S) { return content(S).last_flag; }

// A(i, j) = SM_COLUMN_B(A, j)[i - j] for j - smu <= i <= j + ml.
int setup(SUNLinearSolver S, SUNMatrix A) {
  BandLu& lu = content(S);
  const sunindextype n = SM_COLUMNS_B(A), ml = SM_LBAND_B(A), smu = SM_SUBAND_B(A);
  if (smu < std::min<sunindextype>(n - 1, SM_UBAND_B(A) + ml)) return SUNLS_ILL_INPUT;
  lu.pivot.resize(n);
  lu.inverse_diagonal.resize(n);
  bool swapped = false;
  for (sunindextype k = 0; k < n; ++k) {
    double* col_k = SM_COLUMN_B(A, k);
    const sunindextype last = std::min(n - 1, k + ml);
    sunindextype l = k;
    for (sunindextype i = k + 1; i <= last; ++i)
      if (std::abs(col_k[i - k]) > std::abs(col_k[l - k])) l = i;
    lu.pivot[k] = l;
    if (col_k[l - k] == 0.0) {
      lu.last_flag = k + 1;
      return SUNLS_LUFACT_FAIL;  // recoverable: the integrator retries with a smaller step
    }
    const sunindextype last_col = std::min(n - 1, k + smu);
    swapped = swapped || l != k;
    if (l != k)
      for (sunindextype j = k; j <= last_col; ++j) {
        double* col_j = SM_COLUMN_B(A, j);
        std::swap(col_j[l - j], col_j[k - j]);
      }
    const double inv_pivot = 1.0 / col_k[0];
    lu.inverse_diagonal[k] = inv_pivot;
    for (sunindextype i = k + 1; i <= last; ++i) col_k[i - k] *= inv_pivot;
    for (sunindextype j = k + 1; j <= last_col; ++j) {
      double* col_j = SM_COLUMN_B(A, j);
      const double a_kj = col_j[k - j];
      if (a_kj == 0.0) continue;
      for (sunindextype i = k + 1; i <= last; ++i) col_j[i - j] -= col_k[i - k] * a_kj;
    }
  }
  // Without a row swap no fill-in reaches beyond the matrix's own upper bandwidth (the extra
  // storage rows hold zeros), so the back substitution can skip them.
  lu.upper = swapped ? smu : std::min<sunindextype>(smu, SM_UBAND_B(A));
  lu.last_flag = 0;
  return SUNLS_SUCCESS;
}

int solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype) {
  const BandLu& lu = content(S);
  const sunindextype n = SM_COLUMNS_B(A), ml = SM_LBAND_B(A), upper = lu.upper;
  double* y = NV_DATA_S(x);
  if (x != b) std::copy_n(NV_DATA_S(b), n, y);
  for (sunindextype k = 0; k < n; ++k) {  // L y = P b
    const sunindextype l = lu.pivot[k];
    if (l != k) std::swap(y[l], y[k]);
    const double* col_k = SM_COLUMN_B(A, k);
    const double yk = y[k];
    for (sunindextype i = k + 1, last = std::min(n - 1, k + ml); i <= last; ++i)
      y[i] -= col_k[i - k] * yk;
  }
  for (sunindextype k = n - 1; k >= 0; --k) {  // U x = y
    const double* col_k = SM_COLUMN_B(A, k);
    const double yk = y[k] * lu.inverse_diagonal[k];
    y[k] = yk;
    for (sunindextype i = std::max<sunindextype>(0, k - upper); i < k; ++i) y[i] -= col_k[i - k] * yk;
  }
  return SUNLS_SUCCESS;
}

int free_solver(SUNLinearSolver S) {
  if (S == nullptr) return SUNLS_SUCCESS;
  delete static_cast<BandLu*>(S->content);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

}  // namespace

LinearSolver make_band_lu_solver(sunindextype n, SUNContext ctx) {
  SUNLinearSolver S = check_created(SUNLinSolNewEmpty(ctx), "SUNLinSolNewEmpty");
  S->ops->gettype = get_type;
  S->ops->getid = get_id;
  S->ops->setup = setup;
  S->ops->solve = solve;
  S->ops->lastflag = last_flag;
  S->ops->free = free_solver;
  S->content = new (std::nothrow) BandLu{std::vector<sunindextype>(n), std::vector<double>(n), 0, 0};
  if (S->content == nullptr) {
    SUNLinSolFreeEmpty(S);
    check(-1, "make_band_lu_solver", 0.0, Package::sundials);
  }
  return LinearSolver(S);
}

}  // namespace sift::continuum::sundials
