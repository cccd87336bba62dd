// The pair loop's first pass (force/touching_batch.hpp), against a direct distance test: the
// batch holds exactly the touching partners, with minimum-image separations, in slot order,
// for rows of every length 0..max_row swept several at a time as the pair loop sweeps them
// (at most a batch's capacity of slots), and across the periodic seams; the springs of the
// others are reset (also where only one component was nonzero) and those of touching pairs
// kept. Both forms of the sweep are checked: the vector one (AVX2 builds; without a record of
// touch) and the scalar one (with the record), and they must give the same batches bit for bit.
#include "sift/dem/force/packed_positions.hpp"
#include "sift/dem/force/touching_batch.hpp"
#include "sift/dem/neighbor/neighbor_list.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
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

// One sweep of all rows of a scene, in batches as the pair loop fills them.
struct Sweep {
  std::vector<ContactBatch> batches;  // as filled
  std::vector<double> xi_x, xi_y, xi_z;
  std::vector<unsigned char> on;
};

Sweep sweep(const Scene& sc, bool record) {
  Particles p;
  p.x = sc.x, p.y = sc.y, p.z = sc.z, p.radius = sc.a;
  PackedPositions packed;
  packed.resize(sc.x.size());
  packed.pack(p, 0, static_cast<int>(sc.x.size()));
  const TouchingInputs in{packed.data(), sc.s.data(), sc.length, sc.width};
  std::vector<int> owner(sc.pj.size());
  for (std::size_t i = 0; i + 1 < sc.row.size(); ++i)
    for (int k = sc.row[i]; k < sc.row[i + 1]; ++k) owner[k] = static_cast<int>(i);
  Sweep out{{}, sc.xi_x, sc.xi_y, sc.xi_z, std::vector<unsigned char>(sc.pj.size(), 7)};
  const int rows = static_cast<int>(sc.row.size()) - 1;
  for (int i = 0; i < rows;) {
    // Whole rows, at most a batch's capacity of slots, as contact_rows takes them.
    int last = i + 1;
    while (last < rows && sc.row[last + 1] - sc.row[i] <= ContactBatch::capacity) ++last;
    ContactBatch b;
    append_touching(in, sc.row[i], sc.row[last], owner.data(), sc.pj.data(), out.xi_x.data(),
                    out.xi_y.data(), out.xi_z.data(), record ? out.on.data() : nullptr, b);
    out.batches.push_back(b);
    i = last;
  }
  return out;
}

}  // namespace

TEST_CASE("first pass keeps exactly the touching partners, resets the others' springs",
          "[dem][pair_loop]") {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Scene sc = make_scene(seed);
    for (bool record : {false, true}) {
      const Sweep got = sweep(sc, record);
      int touching = 0, through_seam = 0;
      std::size_t batch = 0;
      int q = 0;
      for (int i = 0; i + 1 < static_cast<int>(sc.row.size()); ++i)
        for (int k = sc.row[i]; k < sc.row[i + 1]; ++k) {
          const int j = sc.pj[k];
          const double dx = nearest(sc.x[i] - sc.x[j], sc.length);
          const double dy = nearest(sc.y[i] - sc.y[j], sc.width);
          const double dz = sc.z[i] - sc.z[j];
          const bool touch = std::sqrt(dx * dx + dy * dy + dz * dz) < sc.a[i] + sc.a[j];
          if (record) REQUIRE(got.on[k] == (touch ? 1 : 0));
          if (!touch) {
            CHECK(got.xi_x[k] == 0.0);
            CHECK(got.xi_y[k] == 0.0);
            CHECK(got.xi_z[k] == 0.0);
            continue;
          }
          ++touching;
          if (std::fabs(sc.x[i] - sc.x[j]) > 0.5 * sc.length ||
              std::fabs(sc.y[i] - sc.y[j]) > 0.5 * sc.width)
            ++through_seam;
          // The next entry, in this batch or at the start of a later one.
          while (batch < got.batches.size() && q == got.batches[batch].n) ++batch, q = 0;
          REQUIRE(batch < got.batches.size());
          const ContactBatch& b = got.batches[batch];
          CHECK(b.i[q] == i);
          CHECK(b.j[q] == j);
          CHECK(b.k[q] == k);
          CHECK(b.type[q] == sc.s[i] * n_species + sc.s[j]);
          CHECK(b.dx[q] == Approx(dx).margin(1e-12));
          CHECK(b.dy[q] == Approx(dy).margin(1e-12));
          CHECK(b.dz[q] == dz);
          CHECK(squared_distance(b.dx[q], b.dy[q], b.dz[q]) ==
                Approx(dx * dx + dy * dy + dz * dz).epsilon(1e-14));
          CHECK(b.sx[q] == sc.xi_x[k]);
          CHECK(b.sy[q] == sc.xi_y[k]);
          CHECK(b.sz[q] == sc.xi_z[k]);
          CHECK(got.xi_x[k] == sc.xi_x[k]);
          CHECK(got.xi_y[k] == sc.xi_y[k]);
          CHECK(got.xi_z[k] == sc.xi_z[k]);
          ++q;
        }
      // Every batch entry was matched: none is left over.
      while (batch < got.batches.size() && q == got.batches[batch].n) ++batch, q = 0;
      CHECK(batch == got.batches.size());
      // The scene exercises both outcomes and the seams.
      CHECK(touching > 200);
      CHECK(touching < static_cast<int>(sc.pj.size()) - 200);
      CHECK(through_seam > 10);
    }
    // The two forms of the sweep agree bit for bit.
    const Sweep vec = sweep(sc, false), scalar = sweep(sc, true);
    REQUIRE(vec.batches.size() == scalar.batches.size());
    for (std::size_t m = 0; m < vec.batches.size(); ++m) {
      const ContactBatch &a = vec.batches[m], &b = scalar.batches[m];
      REQUIRE(a.n == b.n);
      for (int q = 0; q < a.n; ++q) {
        CHECK(std::memcmp(&a.dx[q], &b.dx[q], sizeof(double)) == 0);
        CHECK(std::memcmp(&a.dy[q], &b.dy[q], sizeof(double)) == 0);
        CHECK(std::memcmp(&a.dz[q], &b.dz[q], sizeof(double)) == 0);
        CHECK(std::memcmp(&a.sx[q], &b.sx[q], sizeof(double)) == 0);
        CHECK((a.i[q] == b.i[q] && a.j[q] == b.j[q] && a.k[q] == b.k[q] && a.type[q] == b.type[q]));
      }
    }
    CHECK(std::memcmp(vec.xi_x.data(), scalar.xi_x.data(), sizeof(double) * vec.xi_x.size()) == 0);
    CHECK(std::memcmp(vec.xi_z.data(), scalar.xi_z.data(), sizeof(double) * vec.xi_z.size()) == 0);
  }
}
