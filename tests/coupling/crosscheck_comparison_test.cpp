// sift crosscheck's comparison on synthetic runs whose truth is known: two engines sampling the
// same mean agree, a shift of 12 combined errors disagrees (3 seeds a side), the seed spread replaces the block
// errors when it is larger, and fit residuals are judged only from two seeds or more.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "sift/coupling/crosscheck/comparison.hpp"

using namespace sift::coupling::crosscheck;

namespace {

RunSummary run(double mean, double se, std::mt19937& rng, double profile_shift = 0.0) {
  std::normal_distribution<double> noise(0.0, se);
  RunSummary r;
  r.scalars["B"] = {mean + noise(rng), se};
  r.scalars["q_pde_fit"] = {mean + noise(rng), 1e-9};  // a fit residual: far too small
  r.spread_only["q_pde_fit"] = true;
  Series s;
  for (int k = 0; k < 200; ++k) {
    s.x.push_back(0.1 * k);
    s.value.push_back(std::sin(0.1 * k) + profile_shift + noise(rng));
    s.se.push_back(se);
    s.inside.push_back(k >= 10);
  }
  r.series["u(z)"] = s;
  return r;
}

const Row& row(const Verdict& v, const std::string& name) {
  for (const Row& r : v.rows)
    if (r.name == name) return r;
  FAIL("no row " << name);
  return v.rows.front();
}

}  // namespace

TEST_CASE("crosscheck: equal statistics agree, shifted ones do not", "[crosscheck]") {
  std::mt19937 rng(3);
  const double se = 0.01;
  const auto a = combine({run(1.0, se, rng), run(1.0, se, rng), run(1.0, se, rng)});
  const auto b = combine({run(1.0, se, rng), run(1.0, se, rng), run(1.0, se, rng)});
  const Verdict same = compare(a, b);
  CHECK(same.agree);
  CHECK(row(same, "u(z)").points == 190);
  CHECK(row(same, "u(z)").z < profile_rms_z_max);
  // The seed mean of 3 runs: error se / sqrt(3) (block errors and spread agree on it).
  CHECK(a.scalars.at("B").se == Approx(se / std::sqrt(3.0)).epsilon(0.6));

  // 3 seeds a side: errors from 4 degrees of freedom, bound t = 6.62. A shift of 12 expected
  // combined errors is beyond it; one of 2 is not (few seeds cannot resolve it).
  const double err = std::sqrt(2.0) * se / std::sqrt(3.0);
  auto shifted_by = [&](double k) {
    return combine({run(1.0 + k * err, se, rng), run(1.0 + k * err, se, rng),
                    run(1.0 + k * err, se, rng)});
  };
  const Verdict off = compare(a, shifted_by(12));
  CHECK_FALSE(off.agree);
  CHECK_FALSE(row(off, "B").agree);
  CHECK(row(off, "B").bound == Approx(6.62));
  CHECK(row(compare(a, shifted_by(2)), "B").agree);
  const auto profile_off = combine({run(1.0, se, rng, 0.05), run(1.0, se, rng, 0.05)});
  CHECK_FALSE(row(compare(a, profile_off), "u(z)").agree);
}

TEST_CASE("crosscheck: the seed spread counts when it exceeds the block errors", "[crosscheck]") {
  std::mt19937 rng(5);
  // Block errors of 0.001 but realisations spread by 0.05 (a chaotic flow's run-to-run spread).
  std::vector<RunSummary> runs;
  for (double v : {0.9, 1.0, 1.1}) {
    RunSummary r = run(v, 0.001, rng);
    runs.push_back(r);
  }
  const auto side = combine(runs);
  CHECK(side.scalars.at("B").se == Approx(0.1 / std::sqrt(3.0)).epsilon(0.1));
}

TEST_CASE("crosscheck: a fit residual is judged from the seed spread only", "[crosscheck]") {
  std::mt19937 rng(7);
  const auto one_a = combine({run(1.0, 0.01, rng)}), one_b = combine({run(1.0, 0.01, rng)});
  const Verdict v1 = compare(one_a, one_b);
  CHECK_FALSE(row(v1, "q_pde_fit").judged);  // one seed: no spread, 1e-9 is not an error
  CHECK(v1.agree);
  const auto two_a = combine({run(1.0, 0.01, rng), run(1.0, 0.01, rng)});
  const auto two_b = combine({run(1.0, 0.01, rng), run(1.0, 0.01, rng)});
  CHECK(row(compare(two_a, two_b), "q_pde_fit").judged);
}

TEST_CASE("crosscheck: bounds widen to Student's t for few seeds", "[crosscheck]") {
  CHECK(scalar_bound(1, 1) == scalar_z_max);
  CHECK(scalar_bound(1, 5) == scalar_z_max);   // one side without a spread: block errors
  CHECK(scalar_bound(2, 2) == Approx(19.21));  // 2 degrees of freedom
  CHECK(scalar_bound(3, 3) == Approx(6.62));
  CHECK(scalar_bound(100, 100) == Approx(3.07));  // t(120): never below t itself
  CHECK(t_bound(1.4) == Approx(235.8));          // Welch dof rounds down: cautious
  CHECK(profile_bound(3, 3) == Approx(profile_rms_z_max * std::sqrt(2.0)));
  // Monotone: more seeds never loosen the bound.
  for (int n = 2; n < 40; ++n) CHECK(scalar_bound(n + 1, n + 1) <= scalar_bound(n, n));
}

TEST_CASE("crosscheck: a quantity on one side only is reported, not judged, nothing judged is "
          "no agreement",
          "[crosscheck]") {
  std::mt19937 rng(9);
  RunSummary unsteady = run(1.0, 0.01, rng);
  unsteady.scalars.erase("B");  // e.g. no steady fit on this engine's seed
  const auto a = combine({run(1.0, 0.01, rng)}), b = combine({unsteady});
  const Verdict v = compare(a, b);
  CHECK_FALSE(row(v, "B").judged);
  CHECK(std::isnan(row(v, "B").b));
  CHECK(v.agree);  // the profiles still agree
  CHECK_FALSE(compare(SideSummary{}, SideSummary{}).agree);
}
