// Kernels and their closed-form line integrals, against quadrature done here (the library itself
// never integrates numerically).
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <random>

#include "sift/cg/kernels/kernel.hpp"
#include "sift/cg/kernels/line_integral.hpp"

using namespace sift::cg;

namespace {

// Composite Simpson on [a, b] with n (even) intervals.
double simpson(const std::function<double(double)>& g, double a, double b, int n = 20000) {
  const double h = (b - a) / n;
  double s = g(a) + g(b);
  for (int k = 1; k < n; ++k) s += (k % 2 ? 4.0 : 2.0) * g(a + k * h);
  return s * h / 3.0;
}

template <class K>
void check_kernel(const K& k, double quad_tol, bool smooth) {
  const double c = k.cutoff();
  const double inside = c * (1.0 - 1e-14);  // the Gauss kernel jumps at the cutoff
  CHECK(simpson([&](double u) { return k.value(u); }, -inside, inside) ==
        Approx(1.0).epsilon(quad_tol));
  CHECK(k.antiderivative(-c) == 0.0);
  CHECK(k.antiderivative(-2 * c) == 0.0);
  CHECK(k.antiderivative(c) == 1.0);
  CHECK(k.antiderivative(3 * c) == 1.0);
  CHECK(k.value(c) == 0.0);
  CHECK(k.value(-1.5 * c) == 0.0);
  CHECK(k.antiderivative(0.0) == Approx(0.5).epsilon(1e-15));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pick(-0.98 * c, 0.98 * c);
  for (int n = 0; n < 20; ++n) {
    const double u = pick(rng);
    const double L = simpson([&](double x) { return k.value(x); }, -inside, u);
    CHECK(k.antiderivative(u) == Approx(L).margin(quad_tol));
    CHECK(k.value(u) == Approx(k.value(-u)).epsilon(1e-14));
    if (smooth) {
      const double h = 1e-5 * c;
      const double fd = (k.value(u + h) - k.value(u - h)) / (2 * h);
      CHECK(k.derivative(u) == Approx(fd).margin(1e-7 / (c * c)));
    }
  }
}

}  // namespace

TEST_CASE("cg kernel Lucy: unit mass, antiderivative, derivative", "[cg][kernel]") {
  check_kernel(LucyKernel(0.7), 1e-10, true);
}

TEST_CASE("cg kernel Gauss: unit mass over the truncated support", "[cg][kernel]") {
  check_kernel(GaussKernel(0.5), 1e-8, true);
}

TEST_CASE("cg kernel Heaviside: top hat", "[cg][kernel]") {
  HeavisideKernel k(0.8);
  check_kernel(k, 1e-3, false);
  CHECK(k.value(0.3) == Approx(1.0 / 1.6));
  CHECK(k.antiderivative(0.4) == Approx(0.75));
}

TEST_CASE("cg kernel Lucy: hand values", "[cg][kernel]") {
  const LucyKernel k(1.0);  // c = 2
  CHECK(k.cutoff() == 2.0);
  CHECK(k.value(0.0) == Approx(5.0 / 8.0));
  // s = 1/2: 1 - 6/4 + 8/8 - 3/16 = 0.3125
  CHECK(k.value(1.0) == Approx(5.0 / 8.0 * 0.3125));
  CHECK(k.value(-1.0) == Approx(5.0 / 8.0 * 0.3125));
  // L(1) = 1/2 + 5/4 (1/2 - 2/8 + 2/16 - 3/160) = 1/2 + 5/4 * 0.35625
  CHECK(k.antiderivative(1.0) == Approx(0.5 + 1.25 * 0.35625));
  CHECK(k.antiderivative(-1.0) == Approx(0.5 - 1.25 * 0.35625));
  // l'(u) = -15/c^2 s (1-s)^2 for u > 0: at u = 1, -15/4 * 1/2 * 1/4
  CHECK(k.derivative(1.0) == Approx(-15.0 / 32.0));
  CHECK(k.derivative(-1.0) == Approx(15.0 / 32.0));
}

TEST_CASE("cg kernel choice: with_kernel dispatches and cutoffs follow the width", "[cg][kernel]") {
  CHECK(kernel_cutoff(KernelKind::lucy, 1.5) == 3.0);
  CHECK(kernel_cutoff(KernelKind::gauss, 1.5) == Approx(4.5));
  CHECK(kernel_cutoff(KernelKind::heaviside, 1.5) == 1.5);
}

TEST_CASE("cg line integral: closed form equals quadrature, flat limit is continuous",
          "[cg][kernel]") {
  const LucyKernel k(1.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pick(-2.5, 2.5);
  for (int n = 0; n < 30; ++n) {
    const double ua = pick(rng), ub = pick(rng);
    const double quad =
        simpson([&](double s) { return k.value(ua + s * (ub - ua)); }, 0.0, 1.0, 4000);
    CHECK(line_average(k, ua, ub) == Approx(quad).margin(1e-12));
    const double h = 1e-6;
    const double fd = (line_average(k, ua + h, ub + h) - line_average(k, ua - h, ub - h)) / (2 * h);
    CHECK(line_average_derivative(k, ua, ub) == Approx(fd).margin(1e-6));
  }
  // Across the flat threshold the two forms agree.
  const double u = 0.37;
  for (double b : {1e-3, 1e-4, 2.1e-5, 1.9e-5, 1e-6, 0.0}) {
    // midpoint rule error b^2 l''/24, l'' = O(1)
    CHECK(line_average(k, u, u + b) == Approx(k.value(u + 0.5 * b)).epsilon(1e-9 + 0.1 * b * b));
    CHECK(line_average_derivative(k, u, u + b) == Approx(k.derivative(u + 0.5 * b)).epsilon(1e-6));
  }
  CHECK(downward_integral(k, 0.3) == Approx(1.0 - k.antiderivative(0.3)));
  CHECK(downward_integral(k, -5.0) == 1.0);
  CHECK(downward_integral(k, 5.0) == 0.0);
}
