// The pair loop's first pass (force/touching_batch.hpp), against a direct distance test: the
// batch holds exactly the touching partners, with minimum-image separations, in slot order,
// for rows of every length 0..max_row appended one after another, and across the periodic
// seams; the springs of the others are reset (also where only one component was nonzero) and
// those of touching pairs kept.
#include "sift/dem/force/touching_batch.hpp"
#include "sift/dem/neighbor/neighbor_list.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

using namespace sift::dem;

namespace {

struct Scene {
  double length = 7.0, width = 5.0;
  std::vector<double> x, y, z, a;
  std::vector<int> s;
  std::vector<int> pj;                  // partners of particle 0, then of particle 1, ...
  std::vector<int> row;                 // CSR over rows
  std::vector<double> xi_x, xi_y, xi_z; // springs, all nonzero to start with
};

// Particles scattered in a small periodic box so that about half the listed pairs touch, some
// of them only through a seam; rows of every length from 0 to max_row.
Scene make_scene(unsigned seed) {
  Scene sc;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 400;
  for (int p = 0; p < n; ++p) {
    sc.x.push_back(sc.length * u(rng));
    sc.y.push_back(sc.width * u(rng));
    sc.z.push_back(2.0 * u(rng));
    sc.a.push_back(u(rng) < 0.5 ? 0.5 : 0.75);
    sc.s.push_back(sc.a.back() > 0.6 ? 1 : 0);
  }
  sc.row.push_back(0);
  for (int i = 0; i <= max_row; ++i) {
    for (int m = 0; m < i; ++m) sc.pj.push_back(static_cast<int>(u(rng) * n) % n);
    sc.row.push_back(static_cast<int>(sc.pj.size()));
  }
  // Springs: most nonzero, some zero, some with one nonzero component only.
  for (std::size_t k = 0; k < sc.pj.size(); ++k) {
    const double w = u(rng);
    sc.xi_x.push_back(w < 0.2 ? 0.0 : u(rng) - 0.5);
    sc.xi_y.push_back(w < 0.3 ? 0.0 : u(rng) - 0.5);
    sc.xi_z.push_back(w < 0.1 || (w > 0.2 && w < 0.3) ? -u(rng) : 0.0);
  }
  return sc;
}

double nearest(double d, double side) { return d - side * std::round(d / side); }

}  // namespace

TEST_CASE("first pass keeps exactly the touching partners, resets the others' springs",
          "[dem][pair_loop]") {
  for (unsigned seed : {1u, 2u, 3u}) {
    Scene sc = make_scene(seed);
    const Scene before = sc;
    const TouchingInputs in{sc.x.data(), sc.y.data(), sc.z.data(), sc.a.data(), sc.s.data(),
                            sc.length, sc.width};
    std::vector<unsigned char> on(sc.pj.size(), 7);
    int touching = 0, through_seam = 0;
    // One batch over several rows, as the pair loop fills it: each row appends after the last.
    ContactBatch b;
    for (int i = 0; i <= max_row; ++i) {
      if (b.n + max_row > ContactBatch::capacity) b.n = 0;
      const int first = b.n;
      append_touching(in, i, sc.row[i], sc.row[i + 1], sc.pj.data(), sc.xi_x.data(),
                      sc.xi_y.data(), sc.xi_z.data(), on.data(), b);
      int q = first;
      for (int k = sc.row[i]; k < sc.row[i + 1]; ++k) {
        const int j = sc.pj[k];
        const double dx = nearest(sc.x[i] - sc.x[j], sc.length);
        const double dy = nearest(sc.y[i] - sc.y[j], sc.width);
        const double dz = sc.z[i] - sc.z[j];
        const bool touch = std::sqrt(dx * dx + dy * dy + dz * dz) < sc.a[i] + sc.a[j];
        REQUIRE(on[k] == (touch ? 1 : 0));
        if (!touch) {
          CHECK(sc.xi_x[k] == 0.0);
          CHECK(sc.xi_y[k] == 0.0);
          CHECK(sc.xi_z[k] == 0.0);
          continue;
        }
        ++touching;
        if (std::fabs(sc.x[i] - sc.x[j]) > 0.5 * sc.length ||
            std::fabs(sc.y[i] - sc.y[j]) > 0.5 * sc.width)
          ++through_seam;
        REQUIRE(q < b.n);
        CHECK(b.i[q] == i);
        CHECK(b.j[q] == j);
        CHECK(b.k[q] == k);
        CHECK(b.type[q] == sc.s[i] * n_species + sc.s[j]);
        CHECK(b.dx[q] == Approx(dx).margin(1e-12));
        CHECK(b.dy[q] == Approx(dy).margin(1e-12));
        CHECK(b.dz[q] == dz);
        CHECK(squared_distance(b.dx[q], b.dy[q], b.dz[q]) ==
              Approx(dx * dx + dy * dy + dz * dz).epsilon(1e-14));
        CHECK(b.sx[q] == before.xi_x[k]);
        CHECK(b.sy[q] == before.xi_y[k]);
        CHECK(b.sz[q] == before.xi_z[k]);
        CHECK(sc.xi_x[k] == before.xi_x[k]);
        CHECK(sc.xi_y[k] == before.xi_y[k]);
        CHECK(sc.xi_z[k] == before.xi_z[k]);
        ++q;
      }
      CHECK(b.n == q);
    }
    // The scene exercises both outcomes and the seams.
    CHECK(touching > 200);
    CHECK(touching < static_cast<int>(sc.pj.size()) - 200);
    CHECK(through_seam > 10);
  }
}
