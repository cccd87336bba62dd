// NeighborBuilder against brute force, pair by pair: both lists (flowing partners j > i, fixed
// base partners) hold exactly the pairs within a_i + a_j + skin under the minimum image, for
// boxes of 1, 2 and many cells across, particles sorted by cell (the contiguous, vectorised
// search) or not (the per-member search), bases of none to many particles (runs near the end
// of the arrays, where the search cannot pad its loads), and the lists do not depend on how
// the rows were shared between ranges.
#include "sift/dem/neighbor/neighbor_list.hpp"
#include "sift/dem/particles.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>
#include <random>
#include <set>
#include <utility>
#include <vector>

using namespace sift::dem;

namespace {

constexpr double skin = 0.2;

// nf flowing particles (radii 0.5 and 0.75) in a length x width box, z in [0.4, height), and
// nb base particles (radius 0.5) at z = 0, all at random.
Particles scatter(int nf, int nb, double length, double width, double height, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p;
  p.resize(nf + nb);
  p.n_flow = nf;
  for (int k = 0; k < nf + nb; ++k) {
    const bool flowing = k < nf;
    p.x[k] = length * u(rng);
    p.y[k] = width * u(rng);
    p.z[k] = flowing ? 0.4 + (height - 0.4) * u(rng) : 0.0;
    p.radius[k] = flowing && u(rng) < 0.4 ? 0.75 : 0.5;
    p.species[k] = flowing ? (p.radius[k] > 0.6 ? 1 : 0) : 2;
    p.id[k] = k;
  }
  return p;
}

// Pairs (i, j) within the skin, and how many pairs were within 1e-9 of the skin's edge (where
// rounding may decide either way: the scenes are drawn so that there are none).
struct Truth {
  std::set<std::pair<int, int>> flowing, base;
  int ambiguous = 0;
};

Truth brute_force(const Particles& p, Box box) {
  Truth t;
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < p.n_flow; ++i)
    for (int j = i + 1; j < n; ++j) {
      double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
      dx -= box.length * std::round(dx / box.length);
      dy -= box.width * std::round(dy / box.width);
      const double dz = p.z[i] - p.z[j];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz), s = p.radius[i] + p.radius[j] + skin;
      if (std::fabs(r - s) < 1e-9) ++t.ambiguous;
      if (r < s) (j < p.n_flow ? t.flowing : t.base).insert({i, j});
    }
  return t;
}

NeighborList build(const Particles& p, Box box, int ranges, const CellOrder* sorted_by = nullptr) {
  NeighborBuilder b;
  b.prepare(p, p.x.data(), p.y.data(), p.z.data(), box, skin, ranges, sorted_by);
  for (int r = 0; r < b.ranges(); ++r) b.rows(r);
  NeighborList out;
  b.finish(false, 2, out);
  return out;
}

// Returns the re-sort, whose binning the builder may take instead of its own.
CellOrder sort_by_cell(Particles& p, Box box, double cutoff = 1.5 + skin) {
  CellOrder o = cell_order(p, box, cutoff);  // the builder's grid: a_max = 0.75
  p.permute_prefix(o.order);
  std::iota(p.id.begin(), p.id.end(), 0);  // ids follow the new order, as brute force does
  return o;
}

}  // namespace

TEST_CASE("neighbour lists hold exactly the pairs within the skin, sorted or not, any box",
          "[dem][neighbor]") {
  struct Scene {
    double length, width;
    int nf, nb;
  };
  // Cells of 2 a_max + skin = 1.7: 1 x 1, 2 x 2, 2 x 1 and 7 x 3 cells across.
  const Scene scenes[] = {{1.65, 1.65, 6, 0}, {3.5, 3.5, 40, 3}, {3.5, 1.65, 30, 12},
                          {12.0, 5.5, 300, 90}, {12.0, 5.5, 300, 0}};
  int cases = 0;
  for (const Scene& sc : scenes)
    for (bool sorted : {true, false})
      for (unsigned seed : {1u, 2u}) {
        Particles p = scatter(sc.nf, sc.nb, sc.length, sc.width, 4.0, seed + 17 * sc.nf);
        const Box box{sc.length, sc.width};
        if (sorted) sort_by_cell(p, box);
        const Truth truth = brute_force(p, box);
        REQUIRE(truth.ambiguous == 0);
        const NeighborList one = build(p, box, 1), three = build(p, box, 3);
        std::set<std::pair<int, int>> flowing, base;
        std::size_t slots = 0, base_slots = 0;
        for (int i = 0; i < p.n_flow; ++i) {
          for (int k = one.row[i]; k < one.row[i + 1]; ++k, ++slots) {
            CHECK(one.j[k] > i);
            if (k > one.row[i]) CHECK(one.j[k] > one.j[k - 1]);  // ascending partners
            flowing.insert({i, one.j[k]});
          }
          for (int k = one.base_row[i]; k < one.base_row[i + 1]; ++k, ++base_slots)
            base.insert({i, one.base_j[k]});
        }
        INFO("box " << sc.length << " x " << sc.width << ", " << sc.nf << " flowing, " << sc.nb
                    << " base, " << (sorted ? "sorted" : "unsorted") << ", seed " << seed);
        CHECK(slots == flowing.size());  // no pair listed twice
        CHECK(base_slots == base.size());
        CHECK(flowing == truth.flowing);
        CHECK(base == truth.base);
        // The same lists, slot for slot, however the rows were shared.
        CHECK(three.row == one.row);
        CHECK(three.j == one.j);
        CHECK(three.base_row == one.base_row);
        CHECK(three.base_j == one.base_j);
        ++cases;
      }
  CHECK(cases == 20);
}

// The engine hands the builder the re-sort's binning (its cell starts, the particles being in
// its order) instead of binning them again: the lists must be those of the builder's own
// binning, slot for slot, and a re-sort in another grid (a coarser cutoff) must not be taken.
TEST_CASE("neighbour lists from the re-sort's binning are those of the builder's own",
          "[dem][neighbor]") {
  for (double sort_cutoff : {1.5 + skin, 2.5})
    for (unsigned seed : {3u, 4u}) {
      Particles p = scatter(300, 90, 12.0, 5.5, 4.0, seed);
      const Box box{12.0, 5.5};
      const CellOrder order = sort_by_cell(p, box, sort_cutoff);
      INFO("re-sorted with cutoff " << sort_cutoff << ", seed " << seed);
      const NeighborList own = build(p, box, 1), given = build(p, box, 3, &order);
      const Truth truth = brute_force(p, box);
      REQUIRE(truth.ambiguous == 0);
      std::set<std::pair<int, int>> flowing;
      for (int i = 0; i < p.n_flow; ++i)
        for (int k = given.row[i]; k < given.row[i + 1]; ++k) flowing.insert({i, given.j[k]});
      CHECK(flowing == truth.flowing);
      CHECK(given.row == own.row);
      CHECK(given.j == own.j);
      CHECK(given.base_row == own.base_row);
      CHECK(given.base_j == own.base_j);
    }
}
