// The engine's parallel regions need the team they ask for: with fewer threads (a nested
// region with nesting off; OMP_DYNAMIC and OMP_THREAD_LIMIT do the same) the step barrier would
// wait for a thread that never comes and part of the rows would go uncomputed. Both regions,
// the lone force evaluation of the constructor and the steps, must stop with an error instead.
#include <catch2/catch.hpp>

#include <omp.h>

#include <exception>
#include <functional>
#include <string>

#include "dem_test_util.hpp"
#include "sift/dem/engine.hpp"

using namespace sift::dem;

namespace {

Scene two_particles() {
  Scene s = test::empty_box();
  test::add(s, sift::small, {5.0, 5.0, 5.0});
  test::add(s, sift::small, {6.2, 5.0, 5.0});
  return s;
}

// What f throws when run by one thread of an outer region, nesting off ("" if nothing).
std::string thrown_in_nested_region(const std::function<void()>& f) {
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(1);
  std::string what;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    {
      try {
        f();
      } catch (const std::exception& x) {
        what = x.what();
      }
    }
  }
  omp_set_max_active_levels(levels);
  return what;
}

}  // namespace

TEST_CASE("Engine: a parallel region with fewer threads than asked stops with an error, not a hang",
          "[dem]") {
  DemParams p;
  p.threads = 2;
  const std::string expected = "OpenMP started 1 of the 2 threads asked";
  // The constructor's force evaluation.
  CHECK(thrown_in_nested_region([&] { Engine e(p, two_particles()); }).find(expected) !=
        std::string::npos);
  // The steps of an engine built outside.
  Engine e(p, two_particles());
  CHECK(thrown_in_nested_region([&] { e.advance(10); }).find(expected) != std::string::npos);
  // Outside any region the same engine runs.
  e.advance(10);
  CHECK(e.step_count() == 10);
}
