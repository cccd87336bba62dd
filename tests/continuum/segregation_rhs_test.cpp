#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>
#include <vector>

#include "sift/continuum/schemes/segregation_rhs.hpp"

using namespace sift::continuum;

namespace {
PdeParams params_with(Scheme scheme, double D, int cells = 16) {
  PdeParams p;
  p.q = 1.5;
  p.D = D;
  p.h = 2.0;
  p.cells = cells;
  p.scheme = scheme;
  return p;
}
const Scheme all_schemes[] = {Scheme::godunov_muscl, Scheme::godunov_weno3,
                              Scheme::godunov_first_order, Scheme::central, Scheme::central4};
}  // namespace

TEST_CASE("A uniform state moves only at the walls: large leave the base cell, enter the top", "[continuum][rhs]") {
  for (Scheme s : all_schemes) {
    const SegregationRhs rhs(params_with(s, 0.01));
    std::vector<double> phi(rhs.cells(), 0.3), dphi(rhs.cells());
    rhs(phi, dphi);
    const double F = 1.5 * 0.3 * 0.7, dz = 2.0 / 16;
    CHECK(dphi.front() == Approx(-F / dz));
    CHECK(dphi.back() == Approx(F / dz));
    for (int i = 1; i + 1 < rhs.cells(); ++i) CHECK(std::abs(dphi[i]) < 1e-14);
  }
}

TEST_CASE("Pure and segregated states are stationary", "[continuum][rhs]") {
  for (Scheme s : all_schemes) {
    const SegregationRhs rhs(params_with(s, 0.0));
    std::vector<double> dphi(rhs.cells());
    for (double v : {0.0, 1.0}) {
      std::vector<double> phi(rhs.cells(), v);
      rhs(phi, dphi);
      for (double d : dphi) CHECK(d == 0.0);
    }
    if (s == Scheme::central || s == Scheme::central4) continue;  // they smear a jump by construction
    std::vector<double> segregated(rhs.cells(), 0.0);
    for (int i = rhs.cells() / 2; i < rhs.cells(); ++i) segregated[i] = 1.0;  // large on top
    rhs(segregated, dphi);
    for (double d : dphi) CHECK(d == 0.0);
  }
}

TEST_CASE("The right-hand side is conservative for arbitrary data and profiles", "[continuum][rhs]") {
  PdeParams p = params_with(Scheme::godunov_muscl, 0.02, 64);
  p.q_profile = {{0.0, 1.0, 2.0}, {0.5, 2.0, 0.1}};
  p.D_profile = {{0.0, 2.0}, {0.01, 0.05}};
  for (Scheme s : all_schemes) {
    p.scheme = s;
    const SegregationRhs rhs(p);
    std::vector<double> phi(rhs.cells()), dphi(rhs.cells());
    for (int i = 0; i < rhs.cells(); ++i) phi[i] = 0.5 + 0.45 * std::sin(0.7 * i * i);
    rhs(phi, dphi);
    double sum = 0.0, scale = 0.0;
    for (double d : dphi) {
      sum += d;
      scale += std::abs(d);
    }
    CHECK(std::abs(sum) <= 1e-13 * scale);
  }
}

TEST_CASE("The full right-hand side is the sum of its IMEX parts, diffusion Jacobian is exact", "[continuum][rhs]") {
  PdeParams p = params_with(Scheme::godunov_muscl, 0.03, 12);
  p.D_profile = {{0.0, 2.0}, {0.01, 0.05}};
  const SegregationRhs rhs(p);
  const int n = rhs.cells();
  std::vector<double> phi(n), full(n), seg(n), dif(n);
  for (int i = 0; i < n; ++i) phi[i] = 0.5 + 0.4 * std::cos(1.3 * i);
  rhs(phi, full);
  rhs.segregation(phi, seg);
  rhs.diffusion(phi, dif);
  for (int i = 0; i < n; ++i) CHECK(full[i] == Approx(seg[i] + dif[i]).margin(1e-12));
  // Diffusion is linear: column j of its Jacobian is diffusion(e_j).
  for (int j = 0; j < n; ++j) {
    std::vector<double> e(n, 0.0), col(n);
    e[j] = 1.0;
    rhs.diffusion(e, col);
    for (int i = 0; i < n; ++i) {
      double expected = 0.0;
      if (i == j) expected = rhs.diffusion_diagonal(i);
      if (j == i - 1) expected = rhs.diffusion_lower(i);
      if (j == i + 1) expected = rhs.diffusion_upper(i);
      CHECK(col[i] == Approx(expected).margin(1e-12));
    }
  }
}

TEST_CASE("Face values of q and D come from the profiles, invalid input is rejected", "[continuum][rhs]") {
  PdeParams p = params_with(Scheme::godunov_muscl, 0.0, 4);
  p.q_profile = {{0.0, 2.0}, {0.0, 4.0}};  // q = 2 z
  const SegregationRhs rhs(p);
  CHECK(rhs.q_face()[1] == Approx(1.0));  // face z = 0.5
  CHECK(rhs.q_face()[3] == Approx(3.0));
  CHECK(rhs.max_abs_q() == Approx(4.0));
  CHECK_FALSE(rhs.has_diffusion());
  CHECK(std::isinf(rhs.cell_peclet()));

  PdeParams bad = params_with(Scheme::godunov_muscl, -1.0);
  CHECK_THROWS_AS(SegregationRhs(bad), std::invalid_argument);
  bad = params_with(Scheme::godunov_muscl, 0.0, 1);
  CHECK_THROWS_AS(SegregationRhs(bad), std::invalid_argument);
  bad = params_with(Scheme::godunov_muscl, 0.0);
  bad.q_profile = {{1.0, 0.0}, {1.0, 1.0}};  // descending z
  CHECK_THROWS_AS(SegregationRhs(bad), std::invalid_argument);
}

TEST_CASE("The banded Jacobian assembled from the face derivatives is the right-hand side's",
          "[continuum][rhs]") {
  // J(i, k) as the BDF integrator assembles it (cvode_bdf.cpp), against central differences of
  // the full right-hand side, column by column; every entry outside the scheme's band is zero.
  PdeParams p = params_with(Scheme::godunov_muscl, 0.03, 12);
  p.D_profile = {{0.0, 2.0}, {0.01, 0.05}};
  for (Scheme s : all_schemes) {
    p.scheme = s;
    const SegregationRhs rhs(p);
    const int n = rhs.cells(), W = SegregationRhs::stencil_width, O = SegregationRhs::stencil_offset;
    std::vector<double> phi(n);
    for (int i = 0; i < n; ++i) phi[i] = 0.5 + 0.3 * std::sin(0.9 * i + 0.2);
    std::vector<double> dG;
    rhs.face_flux_jacobian(phi, dG);
    std::vector<double> J(n * n, 0.0);
    const double inv_dz = 1.0 / rhs.grid().dz();
    for (int j = 1; j < n; ++j)
      for (int m = 0; m < W; ++m) {
        const int k = j - O + m;
        if (dG[W * j + m] == 0.0) continue;
        REQUIRE((k >= 0 && k < n));
        J[(j - 1) * n + k] -= dG[W * j + m] * inv_dz;
        J[j * n + k] += dG[W * j + m] * inv_dz;
      }
    for (int k = 0; k < n; ++k) {
      std::vector<double> up = phi, down = phi, f_up(n), f_down(n);
      up[k] += 1e-6;
      down[k] -= 1e-6;
      rhs(up, f_up);
      rhs(down, f_down);
      for (int i = 0; i < n; ++i) {
        INFO("scheme " << static_cast<int>(s) << " J(" << i << ", " << k << ")");
        CHECK(J[i * n + k] == Approx((f_up[i] - f_down[i]) / 2e-6).margin(1e-5 * inv_dz * inv_dz));
        if (std::abs(i - k) > rhs.bandwidth()) CHECK(J[i * n + k] == 0.0);
      }
    }
  }
}
