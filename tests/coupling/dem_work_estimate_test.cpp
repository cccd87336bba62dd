// sift check's DEM work estimate: the steps it counts are the run's, builds never outnumber
// steps, and a second thread is credited only where the measured runs found a gain (a 373-particle
// scene ran 2x slower on two threads; the 6742-particle paper scene 1.3-1.8x faster).
#include <catch2/catch.hpp>

#include <cmath>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/case/case_summary.hpp"
#include "sift/dem/neighbor/adaptive_skin.hpp"

using sift::coupling::estimated_dem_work;
using sift::coupling::read_case_text;

namespace {
sift::coupling::Case chute(int n_small, int threads, double t_end) {
  return read_case_text("[dem]\nn_small = " + std::to_string(n_small) + "\nthreads = " +
                            std::to_string(threads) + "\nt_end = " + std::to_string(t_end) + "\n",
                        "estimate.toml");
}
}  // namespace

TEST_CASE("DEM work estimate: steps are t_end / dt, builds at most one per step", "[case]") {
  const auto c = chute(300, 1, 100.0);
  const auto w = estimated_dem_work(c);
  CHECK(w.steps == std::ceil(c.dem.t_end / c.dem.time_step));
  CHECK(w.builds <= w.steps);
  CHECK(w.seconds > 0);
  // Twice the simulated time, twice the work.
  CHECK(estimated_dem_work(chute(300, 1, 200.0)).seconds == Approx(2 * w.seconds).epsilon(1e-12));
  // A skin so small that every step rebuilds: builds == steps.
  auto tight = c;
  tight.dem.skin = 1e-4;
  CHECK(estimated_dem_work(tight).builds == w.steps);
}

TEST_CASE("DEM work estimate: a second thread is credited only for large scenes", "[case]") {
  const double small1 = estimated_dem_work(chute(300, 1, 100.0)).seconds;
  const double small2 = estimated_dem_work(chute(300, 2, 100.0)).seconds;
  CHECK(small2 >= small1);  // no gain below about 1100 particles
  const double large1 = estimated_dem_work(chute(5000, 1, 10.0)).seconds;
  const double large2 = estimated_dem_work(chute(5000, 2, 10.0)).seconds;
  CHECK(large2 < large1 / 1.2);
  CHECK(large2 > large1 / 2.0);  // never more than the two cores
}

TEST_CASE("sift check estimates for the CPU class it runs on", "[case]") {
  using sift::coupling::case_summary;
  const auto c = chute(300, 1, 100.0);
  const std::string on_avx512 = case_summary(c, {.avx512 = true});
  const std::string on_avx2 = case_summary(c, {.avx512 = false});
  CHECK(on_avx512.find("AVX-512 (Zen 5) host") != std::string::npos);
  CHECK(on_avx2.find("AVX2 (Zen 3; this CPU has no AVX-512) host") != std::string::npos);
  // Each class has its own costs, within the SIMD width of each other (the loops are not all of a
  // step; the AVX2 host's were measured with a later engine, so which is lower is no rule).
  for (int threads : {1, 2}) {
    const auto t = chute(5000, threads, 10.0);
    const double wide = estimated_dem_work(t, {.avx512 = true}).seconds;
    const double narrow = estimated_dem_work(t, {.avx512 = false}).seconds;
    CHECK(narrow < 2.0 * wide);
    CHECK(wide < 2.0 * narrow);
  }
}

TEST_CASE("DEM work estimate counts the skin the adaptive rule settles at", "[case]") {
  // The count's lists last k s steps, k = 1 / (30 x 0.2 dt): iterate the engine's own rule on
  // such a flow and compare the builds it implies with the estimate's.
  const double builds_per_time_at_02 = 30.0;
  for (double contact_time : {0.005, 0.05}) {
    auto c = chute(5000, 1, 10.0);
    c.dem.contact_time = contact_time;
    c.dem.time_step = contact_time / 50;
    const double k = 1.0 / (builds_per_time_at_02 * 0.2 * c.dem.time_step);
    const sift::dem::AdaptiveSkin rule{c.dem.skin};
    double s = c.dem.skin;
    for (int b = 0; b < 60; ++b) s = rule.next(s, std::max<long long>(1, std::llround(k * s)));
    const auto adaptive = estimated_dem_work(c);
    INFO("t_c " << contact_time << ", settled skin " << s);
    CHECK(adaptive.builds == Approx(builds_per_time_at_02 * 0.2 / s * c.dem.t_end).epsilon(0.01));
    auto fixed = c;
    fixed.dem.adaptive_skin = false;
    const auto at_skin = estimated_dem_work(fixed);
    if (contact_time == 0.005) {
      // Stiff: a smaller skin, more builds and cheaper steps; the total moves by less than the
      // builds do.
      CHECK(s < 0.5 * c.dem.skin);
      CHECK(adaptive.builds > 2 * at_skin.builds);
      CHECK(adaptive.seconds < 1.5 * at_skin.seconds);
    } else {
      CHECK(s == c.dem.skin);  // soft and fast: the best skin is above dem.skin
      CHECK(adaptive.seconds == at_skin.seconds);
    }
  }
}
