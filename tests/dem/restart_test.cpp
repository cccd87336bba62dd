// Checkpoint/restart and determinism on a small flowing chute: save_state + restore_state +
// continue is bitwise identical to the uninterrupted run; two runs with the same thread count
// are bitwise identical, for 1 and 2 threads.
#include "dem/dem_test_util.hpp"

#include <catch2/catch.hpp>

#include <cstring>

using namespace sift::dem;
using sift::dem::test::small_chute;

namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void require_identical(const State& a, const State& b) {
  CHECK(a.step == b.step);
  CHECK(a.t == b.t);
  CHECK(a.rebuilds == b.rebuilds);
  CHECK(a.flow_step == b.flow_step);
  CHECK(a.skin == b.skin);
  for (auto field : {&State::position, &State::velocity, &State::omega, &State::force,
                     &State::torque, &State::spring, &State::wall_spring,
                     &State::reference_position, &State::flow_z, &State::flow_vx, &State::flow_vy})
    CHECK(same_bits(a.*field, b.*field));
  CHECK(a.spring_i == b.spring_i);
  CHECK(a.spring_j == b.spring_j);
  CHECK(a.order == b.order);
}

}  // namespace

TEST_CASE("restore_state and continue is bitwise identical to the uninterrupted run",
          "[dem][restart]") {
  for (int threads : {1, 2}) {
    INFO("threads " << threads);
    const DemParams p = small_chute(threads);
    Engine a(p);
    a.advance(2500);  // landed on the base: contacts, springs and base/wall contacts exist
    const State mid = a.save_state();
    REQUIRE(!mid.spring.empty());
    // The adaptive skin has moved off dem.skin, so the restore must carry it (the next builds'
    // steps depend on it).
    REQUIRE(mid.skin < p.skin);
    a.advance(1000);  // spans several neighbour-list rebuilds
    Engine b(p);
    b.restore_state(mid);
    b.advance(1000);
    CHECK(b.rebuild_count() > mid.rebuilds);
    require_identical(a.save_state(), b.save_state());
  }
}

TEST_CASE("two runs with the same thread count are bitwise identical", "[dem][determinism]") {
  for (int threads : {1, 2}) {
    INFO("threads " << threads);
    Engine a(small_chute(threads)), b(small_chute(threads));
    a.advance(1500);
    b.advance(1500);
    require_identical(a.save_state(), b.save_state());
  }
}

TEST_CASE("one and two threads agree to round-off", "[dem][determinism]") {
  Engine a(small_chute(1)), b(small_chute(2));
  a.advance(300);
  b.advance(300);
  const auto xa = a.positions(), xb = b.positions();
  double worst = 0;
  for (std::size_t k = 0; k < xa.size(); ++k) worst = std::max(worst, (xa[k] - xb[k]).norm());
  CHECK(worst < 1e-9);
}

TEST_CASE("failures name time, step and particle", "[dem][errors]") {
  DemParams p = small_chute(1);
  p.time_step = p.contact_time / 5.0;
  CHECK_THROWS_AS(Engine(p), std::invalid_argument);
  p.allow_large_time_step = true;
  CHECK_NOTHROW(Engine(p));

  // Two particles driven into each other far beyond 10% of a diameter.
  DemParams q;
  q.time_step = q.contact_time / 50.0;
  Scene s = sift::dem::test::empty_box();
  sift::dem::test::add(s, 0, Eigen::Vector3d(5, 5, 5), Eigen::Vector3d(0, 0, 0));
  sift::dem::test::add(s, 0, Eigen::Vector3d(5, 5, 6.01), Eigen::Vector3d(0, 0, -500));
  Engine e(q, s);
  try {
    e.advance(100);
    FAIL("no error");
  } catch (const sift::SimulationError& err) {
    CHECK(err.step() > 0);
    CHECK(err.t() > 0.0);
    CHECK((err.particle() == 0 || err.particle() == 1));
    CHECK(std::string(err.what()).find("overlap") != std::string::npos);
  }
}
