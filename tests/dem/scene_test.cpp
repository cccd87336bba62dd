// The chute scene and the contact listing the coarse-graining relies on.
#include "dem/dem_test_util.hpp"

#include "sift/dem/scene/chute_scene.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace sift::dem;
using Eigen::Vector3d;

namespace {

DemParams chute(int base_layers = 1) {
  DemParams p;
  p.n_small = 400;
  p.n_large = 118;
  p.length = 12.0;
  p.width = 6.0;
  p.time_step = p.contact_time / 10.0;
  p.base_layers = base_layers;
  p.seed = 5;
  return p;
}

double min_gap(const Scene& s, double size_ratio) {
  double gap = HUGE_VAL;
  for (std::size_t i = 0; i < s.position.size(); ++i)
    for (std::size_t j = i + 1; j < s.position.size(); ++j) {
      Vector3d d = s.position[i] - s.position[j];
      d.x() -= s.length * std::round(d.x() / s.length);
      d.y() -= s.width * std::round(d.y() / s.width);
      const double sum = sift::dem::test::radius_of(s.species[i], size_ratio) +
                         sift::dem::test::radius_of(s.species[j], size_ratio);
      gap = std::min(gap, d.norm() - sum);
    }
  return gap;
}

}  // namespace

TEST_CASE("chute scene: base coverage, no overlaps, flowing particles above the base",
          "[dem][scene]") {
  for (int layers : {1, 3}) {
    INFO("base_layers " << layers);
    const DemParams p = chute(layers);
    Rng rng(p.seed);
    const Scene s = make_chute_scene(p, rng);
    int n_small = 0, n_large = 0, n_base = 0;
    double base_top = 0, flow_bottom = HUGE_VAL;
    for (std::size_t k = 0; k < s.species.size(); ++k) {
      if (s.species[k] == 0) ++n_small;
      if (s.species[k] == 1) ++n_large;
      if (s.species[k] == 2) {
        ++n_base;
        base_top = std::max(base_top, s.position[k].z());
      } else {
        flow_bottom = std::min(flow_bottom, s.position[k].z());
      }
    }
    CHECK(n_small == p.n_small);
    CHECK(n_large == p.n_large);
    CHECK(min_gap(s, p.size_ratio) >= 0.0);
    CHECK(flow_bottom > base_top);
    if (layers == 1) {
      // Monolayer on z = 0 at base_coverage of the RSA jamming area fraction.
      const double fraction = n_base * M_PI / 4.0 / (p.length * p.width);
      CHECK(fraction == Approx(p.base_coverage * rsa_jamming_area_fraction).epsilon(0.01));
      CHECK(base_top == 0.0);
    } else {
      CHECK(base_top > 1.0);
    }
    // Same seed, same scene.
    Rng again(p.seed);
    CHECK(make_chute_scene(p, again).position == s.position);
  }
}

TEST_CASE("contacts listed once each add up to every particle's force", "[dem][contacts]") {
  DemParams p = chute();
  p.threads = 2;
  Engine e(p);
  CHECK_NOTHROW(e.for_each_contact([](int, int, const Vector3d&, const Vector3d&) {}));
  e.set_record_contacts(false);
  e.advance(10000);  // landed (t = 5): particle, base and floor-wall contacts
  CHECK_THROWS_AS(e.for_each_contact([](int, int, const Vector3d&, const Vector3d&) {}),
                  std::logic_error);
  e.set_record_contacts(true);
  e.step();
  const auto x = e.positions();
  const auto a = e.radii();
  const auto m = e.masses();
  const auto sp = e.species();
  std::vector<Vector3d> sum(x.size(), Vector3d::Zero());
  int n_base = 0, n_wall = 0, n_pair = 0;
  e.for_each_contact([&](int i, int j, const Vector3d& f, const Vector3d& c) {
    REQUIRE(sp[i] != 2);
    sum[i] += f;
    if (j == Engine::floor_wall_id) {
      ++n_wall;
      CHECK(c.z() <= 0.0);
      CHECK(f.z() > -1e-9);
      return;
    }
    sum[j] -= f;
    if (sp[j] == 2) ++n_base; else ++n_pair;
    // c = r_i - (a_i - delta/2) n lies on the line of centres, as far into j as into i.
    Vector3d d = x[i] - x[j];
    d.x() -= e.length() * std::round(d.x() / e.length());
    d.y() -= e.width() * std::round(d.y() / e.width());
    const double delta = a[i] + a[j] - d.norm();
    CHECK(delta > 0.0);
    Vector3d ci = c - x[i];
    ci.x() -= e.length() * std::round(ci.x() / e.length());
    ci.y() -= e.width() * std::round(ci.y() / e.width());
    CHECK(ci.norm() == Approx(a[i] - 0.5 * delta).epsilon(1e-12));
    CHECK(ci.dot(d) < 0.0);
  });
  CHECK(n_pair > 100);
  CHECK(n_base > 10);
  const auto f = e.forces();
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (sp[i] == 2) continue;
    const Vector3d total = sum[i] + m[i] * e.gravity();
    REQUIRE((total - f[i]).norm() <= 1e-9 * (1.0 + f[i].norm() + sum[i].norm()));
  }
  WARN("contacts: " << n_pair << " particle, " << n_base << " base, " << n_wall << " wall");
}

TEST_CASE("contacts too soft for the layer's weight are refused, with the longest contact time "
          "allowed", "[dem][scene]") {
  DemParams p;
  p.n_small = 1000;
  p.n_large = 0;
  p.length = 20;
  p.width = 5;
  p.restitution = 1.0;
  p.contact_time = 0.1;
  p.time_step = p.contact_time / 50;
  // By hand: depth = 1000 (pi/6) / (0.6 x 100) = 8.727 d_s; k_n = (1/2) pi^2 / t_c^2 = 493.5.
  const double depth = 1000 * M_PI / 6 / 60, kn = 0.5 * M_PI * M_PI / 0.01;
  CHECK(weight_overlap_bound(p) == Approx(depth / kn).epsilon(1e-12));
  const double tc_max = 0.1 * std::sqrt(max_weight_overlap / (depth / kn));  // 0.3363
  p.contact_time = 0.99 * tc_max;
  p.time_step = p.contact_time / 50;
  CHECK(check_chute_scene(p).empty());
  p.contact_time = 1.01 * tc_max;
  p.time_step = p.contact_time / 50;
  const auto bad = check_chute_scene(p);
  REQUIRE(bad.size() == 1);
  CHECK(std::string(bad[0].field) == "contact_time");
  CHECK(bad[0].time_bound == Approx(tc_max).epsilon(1e-12));
}
