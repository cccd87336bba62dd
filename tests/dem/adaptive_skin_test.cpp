// The adaptive skin's rule (neighbor/adaptive_skin.hpp) against its cost model, computed by
// hand: with a list kept k s steps at skin s and a step costing P1 s + B / (k s), the skin
// settles at the minimum of that cost, sqrt((B / P1) / k), within the bounds, from above and
// from below; outside the bounds it stays at the nearer one.
#include "sift/dem/neighbor/adaptive_skin.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace sift::dem;

namespace {

// The skin after `builds` builds of a flow whose lists last k s steps (rounded, as steps are).
double settle(const AdaptiveSkin& rule, double k, double skin, int builds) {
  for (int b = 0; b < builds; ++b)
    skin = rule.next(skin, std::max<long long>(1, std::llround(k * skin)));
  return skin;
}

// A step's cost at skin s for the model's flow: P1 s + B / (k s), with B / P1 = C.
double cost(double s, double k) { return s + AdaptiveSkin::build_cost / (k * s); }

}  // namespace

TEST_CASE("the adaptive skin settles at the cheapest skin of its cost model", "[dem][neighbor]") {
  const AdaptiveSkin rule{0.2};
  // The stiff paper scene's flow: k = 2690 steps per d_s, best skin sqrt(9 / 2690) = 0.058.
  for (double start : {0.2, 0.02}) {
    const double s = settle(rule, 2690.0, start, 30);
    const double best = std::sqrt(9.0 / 2690.0);
    CHECK(s == Approx(best).epsilon(0.01));
    // The minimum of the cost, by scanning it.
    double scan = 0.02, least = cost(scan, 2690.0);
    for (double t = 0.02; t <= 0.2; t += 1e-4)
      if (cost(t, 2690.0) < least) least = cost(t, 2690.0), scan = t;
    CHECK(s == Approx(scan).epsilon(0.01));
  }
  // Half-way (geometrically) per build: from 0.2 towards 0.058 the first step is sqrt(0.2 x 0.058).
  CHECK(rule.next(0.2, std::llround(2690.0 * 0.2)) ==
        Approx(std::sqrt(0.2 * std::sqrt(9.0 / 2690.0))).epsilon(1e-3));
}

TEST_CASE("the adaptive skin stays within a tenth of dem.skin and dem.skin", "[dem][neighbor]") {
  const AdaptiveSkin rule{0.2};
  // A fast flow (a list lasts 2 steps at skin 0.2): the best skin, 0.95, is above the largest.
  CHECK(settle(rule, 10.0, 0.1, 20) == 0.2);
  // A bed nearly at rest (a list lasts 10^6 steps): the best, 0.0007, is below the smallest.
  CHECK(settle(rule, 5e6, 0.2, 20) == Approx(0.02));
  // Never out of bounds, from any interval.
  for (long long steps : {1LL, 3LL, 100LL, 100000LL, 1000000000LL}) {
    const double s = rule.next(0.1, steps);
    CHECK(s >= 0.02 * (1 - 1e-15));
    CHECK(s <= 0.2);
  }
}
