// Error norms against hand-computed values, and a NaN that must not vanish from them: a solve
// gone unstable must not read as a small error.
#include "sift/continuum/error_norms.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

using sift::continuum::error_norms;

TEST_CASE("error norms: mean and largest absolute difference, a NaN propagates", "[pde]") {
  const std::vector<double> exact{0.2, 0.2, 0.2, 0.2};
  const auto e = error_norms(std::vector<double>{0.1, 0.5, 0.2, 0.25}, exact);
  CHECK(e.l1 == Approx((0.1 + 0.3 + 0.0 + 0.05) / 4).epsilon(1e-14));
  CHECK(e.linf == Approx(0.3).epsilon(1e-14));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int at = 0; at < 4; ++at) {
    INFO("NaN at " << at);
    std::vector<double> phi{0.1, 0.5, 0.2, 0.25};
    phi[at] = nan;
    const auto n = error_norms(phi, exact);
    CHECK(std::isnan(n.l1));
    CHECK(std::isnan(n.linf));
  }
}
