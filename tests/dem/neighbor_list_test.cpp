// The Verlet list against brute force: at every step of a fast sheared flow, the contacts the
// engine evaluates are exactly the touching pairs found by testing all pairs. The list is
// rebuilt only when the flow-referenced bound (FlowReference) says it may miss a pair, so a
// bound that is too loose fails here; and the bound itself against a hand-computed shear.
#include "dem/dem_test_util.hpp"

#include "sift/dem/particles.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

using namespace sift::dem;
using sift::small, sift::large, sift::base;
using sift::dem::test::add;
using sift::dem::test::empty_box;

namespace {

// All touching pairs (ids, i < j, j == -1 for the floor wall), by testing every pair with the
// full minimum image.
std::set<std::pair<int, int>> touching_by_brute_force(const Engine& e, bool floor_wall) {
  const auto x = e.positions();
  const auto a = e.radii();
  const auto sp = e.species();
  const double L = e.length(), W = e.width();
  std::set<std::pair<int, int>> out;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (floor_wall && sp[i] != base && x[i].z() < a[i]) out.insert({static_cast<int>(i), -1});
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      if (sp[i] == base && sp[j] == base) continue;
      double dx = x[i].x() - x[j].x(), dy = x[i].y() - x[j].y();
      dx -= L * std::round(dx / L);
      dy -= W * std::round(dy / W);
      const double dz = x[i].z() - x[j].z(), s = a[i] + a[j];
      if (dx * dx + dy * dy + dz * dz < s * s) out.insert({static_cast<int>(i), static_cast<int>(j)});
    }
  }
  return out;
}

std::set<std::pair<int, int>> evaluated_contacts(const Engine& e) {
  std::set<std::pair<int, int>> out;
  e.for_each_contact([&](int i, int j, const Eigen::Vector3d&, const Eigen::Vector3d&) {
    out.insert(j == Engine::floor_wall_id ? std::pair{i, -1} : std::pair{std::min(i, j), std::max(i, j)});
  });
  return out;
}

// Steps the engine, comparing contacts with brute force after every step; returns the number
// of contacts compared over all steps.
long compare_every_step(Engine& e, int steps, bool floor_wall) {
  long compared = 0;
  for (int s = 0; s < steps; ++s) {
    e.step();
    const auto truth = touching_by_brute_force(e, floor_wall);
    const auto seen = evaluated_contacts(e);
    INFO("step " << e.step_count() << ", rebuilds " << e.rebuild_count());
    REQUIRE(seen == truth);
    compared += static_cast<long>(truth.size());
  }
  return compared;
}

}  // namespace

TEST_CASE("the neighbour list misses no touching pair in a fast chute flow", "[dem][neighbor]") {
  DemParams p;
  p.n_small = 250;
  p.n_large = 74;
  p.length = 12.0;
  p.width = 6.0;
  p.angle_deg = 30.0;  // accelerating: speeds of several sqrt(g d_s), strong shear
  p.fill_fraction = 0.3;
  p.contact_time = 0.05;  // the paper's soft contacts (4e-4 s is 0.051 sqrt(d_s/g))
  p.time_step = p.contact_time / 50.0;
  p.seed = 5;
  p.threads = 2;
  Engine e(p);
  e.advance(15000);  // poured onto the base, flowing
  double top = 0.0;
  for (const auto& v : e.velocities()) top = std::max(top, v.x());
  INFO("fastest downslope speed " << top);
  REQUIRE(top > 2.0);  // a flow, not a heap: the fastest particle crosses the skin in few steps
  const long long before = e.rebuild_count();
  CHECK(compare_every_step(e, 600, true) > 600 * 100);  // a dense flow: hundreds of contacts
  // The list went stale and was rebuilt during the comparison (the test saw builds), and it was
  // kept over many steps per build (it saw stale lists, where a loose bound would miss pairs).
  const long long builds = e.rebuild_count() - before;
  INFO("builds during the comparison " << builds);
  CHECK(builds >= 2);
  CHECK(builds < 100);
  INFO("skin " << e.skin());
  CHECK(e.skin() > 0.0);
}

TEST_CASE("the neighbour list misses no touching pair in a sheared gas", "[dem][neighbor]") {
  // No gravity, no walls: a dense gas with a linear shear profile u_x = 2 (z - 6) and random
  // velocities on top; layers slide past each other across the whole box.
  Scene s = empty_box(14.0, 14.0);
  Rng rng(3);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d x(14.0 * rng.uniform(), 14.0 * rng.uniform(), 0.6 + 10.8 * rng.uniform());
    bool free = true;
    for (const auto& y : s.position) free = free && (x - y).norm() > 1.6;
    if (!free) continue;
    const Eigen::Vector3d v(2.0 * (x.z() - 6.0) + rng.uniform() - 0.5, rng.uniform() - 0.5,
                            rng.uniform() - 0.5);
    add(s, small, x, v);
  }
  DemParams p;
  p.n_small = static_cast<int>(s.position.size());
  p.n_large = 0;
  p.time_step = p.contact_time / 20.0;
  Engine e(p, s);
  const long long before = e.rebuild_count();
  // Collisions happen: tens of them, each touching for about t_c/dt = 20 steps.
  CHECK(compare_every_step(e, 1500, false) > 400);
  CHECK(e.rebuild_count() - before >= 2);
}

TEST_CASE("the neighbour list misses no touching pair with an adaptive skin below dem.skin",
          "[dem][neighbor]") {
  // A slower chute with stiff contacts: its lists last long, so the adaptive skin shrinks to a
  // fraction of dem.skin, and the rebuild bound must hold with that skin.
  const DemParams p = sift::dem::test::small_chute(1);
  Engine e(p);
  e.advance(30000);  // poured onto the base and flowing
  const long long before = e.rebuild_count();
  CHECK(compare_every_step(e, 1500, true) > 1500 * 100);
  INFO("skin " << e.skin() << ", builds " << e.rebuild_count() - before);
  CHECK(e.rebuild_count() - before >= 2);
  CHECK(e.skin() < 0.5 * p.skin);
}

TEST_CASE("the flow reference of a linear shear: slope, speeds and the steps a list holds",
          "[dem][neighbor]") {
  // Particles at rest positions with u_x = 0.5 z exactly: the nodes lie on the line.
  Particles p;
  const int n = 200;
  p.resize(n);
  p.n_flow = n;
  for (int i = 0; i < n; ++i) {
    p.z[i] = 0.05 * i;  // 0 .. 9.95
    p.vx[i] = 0.5 * p.z[i];
    p.vy[i] = 0.0;
  }
  FlowReference f = FlowReference::measure(p, 1.0, 0);
  f.finish(p);
  REQUIRE(f.z.size() == 10);
  CHECK(f.bound.slope == Approx(0.5).epsilon(1e-12));
  CHECK(f.bound.max_vx == Approx(0.5 * 9.475).epsilon(1e-12));  // the top bin's mean height
  double ux, uy;
  f.at(3.3, ux, uy);
  CHECK(ux == Approx(1.65).epsilon(1e-12));
  // Nobody deviates (e = 0): the list holds while slope tau cutoff < skin.
  const Box box{100.0, 100.0};
  const double skin = 0.2, cutoff = 1.7, tau_max = skin / (0.5 * cutoff);
  CHECK(f.bound.holds(0.0, 0.99 * tau_max, skin, cutoff, box));
  CHECK_FALSE(f.bound.holds(0.0, 1.01 * tau_max, skin, cutoff, box));
  // With a deviation e the budget shrinks by 2 e.
  CHECK(f.bound.holds(0.04, 0.99 * (skin - 0.08) / (0.5 * cutoff), skin, cutoff, box));
  CHECK_FALSE(f.bound.holds(0.04, 1.01 * (skin - 0.08) / (0.5 * cutoff), skin, cutoff, box));
  // At rest it is the classic criterion: rebuild once someone moved skin/2.
  FlowReference rest;
  rest.finish(p);
  CHECK(rest.bound.holds(0.099, 1e3, skin, cutoff, box));
  CHECK_FALSE(rest.bound.holds(0.101, 1e3, skin, cutoff, box));
  // A small box: the one-shift minimum image needs displacements below a quarter side.
  const Box narrow{8.0, 8.0};
  CHECK_FALSE(f.bound.holds(0.0, 1.0, 10.0, cutoff, narrow));  // 4.74 > 2
}
