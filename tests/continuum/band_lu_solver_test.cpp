// The band LU that replaces SUNLinSol_Band (continuum/integrators/band_lu_solver.cpp)
// against an independent dense solve (Eigen's partial-pivot LU) on random band systems: with
// and without row swaps, several bandwidths, and a singular matrix reported as a recoverable
// factorisation failure (the integrator then retries with a smaller step).
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_band.h>

#include <random>

#include "sift/continuum/integrators/band_lu_solver.hpp"

using namespace sift::continuum::sundials;

namespace {

// Fills a band matrix (and its dense copy) with random entries; dominant = strongly
// diagonally dominant (no row swaps needed), else entries of one size (swaps happen).
Eigen::MatrixXd fill(SUNMatrix A, sunindextype n, sunindextype mu, sunindextype ml, bool dominant,
                     std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (sunindextype j = 0; j < n; ++j)
    for (sunindextype i = std::max<sunindextype>(0, j - mu); i <= std::min(n - 1, j + ml); ++i) {
      double v = u(rng);
      if (i == j && dominant) v += 10.0 * (mu + ml + 1);
      SM_ELEMENT_B(A, i, j) = v;
      dense(i, j) = v;
    }
  return dense;
}

}  // namespace

TEST_CASE("band LU solves random band systems as a dense LU does", "[continuum][linear]") {
  std::mt19937 rng(12345);
  const Context ctx = make_context();
  for (const bool dominant : {true, false})
    for (const sunindextype mu : {1, 2, 3})
      for (const sunindextype ml : {1, 2, 4}) {
        const sunindextype n = 37;
        INFO("dominant " << dominant << " mu " << mu << " ml " << ml);
        // Storage upper bandwidth mu + ml leaves room for the fill-in of row swaps.
        const Matrix A(SUNBandMatrixStorage(n, mu, ml, mu + ml, ctx.get()));
        const Eigen::MatrixXd dense = fill(A.get(), n, mu, ml, dominant, rng);
        Eigen::VectorXd b(n);
        for (auto& v : b) v = std::uniform_real_distribution<double>(-1, 1)(rng);
        const Eigen::VectorXd expect = dense.partialPivLu().solve(b);
        const LinearSolver S = make_band_lu_solver(n, ctx.get());
        REQUIRE(SUNLinSolSetup(S.get(), A.get()) == SUNLS_SUCCESS);
        const Vector x(N_VNew_Serial(n, ctx.get()));
        const Vector rhs(N_VNew_Serial(n, ctx.get()));
        for (sunindextype i = 0; i < n; ++i) NV_Ith_S(rhs.get(), i) = b[i];
        REQUIRE(SUNLinSolSolve(S.get(), A.get(), x.get(), rhs.get(), 0.0) == SUNLS_SUCCESS);
        double err = 0.0;
        for (sunindextype i = 0; i < n; ++i) err = std::max(err, std::abs(NV_Ith_S(x.get(), i) - expect[i]));
        CHECK(err <= 1e-10 * std::max(1.0, expect.cwiseAbs().maxCoeff()));
        // In place (x == b), as CVODE calls it.
        for (sunindextype i = 0; i < n; ++i) NV_Ith_S(rhs.get(), i) = b[i];
        REQUIRE(SUNLinSolSolve(S.get(), A.get(), rhs.get(), rhs.get(), 0.0) == SUNLS_SUCCESS);
        for (sunindextype i = 0; i < n; ++i)
          CHECK(NV_Ith_S(rhs.get(), i) == Approx(NV_Ith_S(x.get(), i)).epsilon(0).margin(1e-14));
      }
}

TEST_CASE("band LU reports a singular matrix as a recoverable failure", "[continuum][linear]") {
  const Context ctx = make_context();
  const sunindextype n = 5;
  const Matrix A(SUNBandMatrixStorage(n, 1, 1, 2, ctx.get()));
  SUNMatZero(A.get());
  for (sunindextype i = 0; i < n; ++i) SM_ELEMENT_B(A.get(), i, i) = i == 2 ? 0.0 : 1.0;
  const LinearSolver S = make_band_lu_solver(n, ctx.get());
  CHECK(SUNLinSolSetup(S.get(), A.get()) == SUNLS_LUFACT_FAIL);
  CHECK(SUNLinSolLastFlag(S.get()) == 3);  // column 3 (1-based), as SUNLinSol_Band reports it
}
