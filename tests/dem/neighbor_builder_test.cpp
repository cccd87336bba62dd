// NeighborBuilder against brute force, pair by pair: both lists (flowing partners j > i, fixed
// base partners) hold exactly the pairs within a_i + a_j + skin under the minimum image, for
// boxes of 1, 2 and many cells across, particles sorted by cell (the contiguous, vectorised
// search) or not (the per-member search), bases of none to many particles (runs near the end
// of the arrays, where the search cannot pad its loads), and the lists do not depend on how
// the rows were shared between ranges. Then the threads' share of the lists against their
// definitions: every reaction goes to its partner or to a ghost of the row's thread, and every
// ghost is summed once, by the thread whose kick range holds its partner.
#include "sift/dem/neighbor/neighbor_list.hpp"
#include "sift/dem/particles.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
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
  b.finish_owners(out);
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
        const NeighborList one = build(p, box, 1);
        std::set<std::pair<int, int>> flowing, base;
        std::size_t slots = 0, base_slots = 0;
        for (int i = 0; i < p.n_flow; ++i) {
          for (int k = one.row[i]; k < one.row[i + 1]; ++k, ++slots) {
            CHECK(one.j[k] > i);
            CHECK(one.owner[k] == i);  // the slot's row
            if (k > one.row[i]) CHECK(one.j[k] > one.j[k - 1]);  // ascending partners
            flowing.insert({i, one.j[k]});
          }
          for (int k = one.base_row[i]; k < one.base_row[i + 1]; ++k, ++base_slots) {
            base.insert({i, one.base_j[k]});
            CHECK(one.base_owner[k] == i);
          }
        }
        INFO("box " << sc.length << " x " << sc.width << ", " << sc.nf << " flowing, " << sc.nb
                    << " base, " << (sorted ? "sorted" : "unsorted") << ", seed " << seed);
        CHECK(slots == flowing.size());  // no pair listed twice
        CHECK(one.owner.size() == one.j.size());
        CHECK(one.base_owner.size() == one.base_j.size());
        CHECK(base_slots == base.size());
        CHECK(flowing == truth.flowing);
        CHECK(base == truth.base);
        // The same lists, slot for slot, however the rows were shared: in thirds, or in the
        // engine's many chunks (ChunkClaims), more chunks than rows included (empty ones).
        for (int chunks : {3, 64, 2 * sc.nf + 1}) {
          INFO(chunks << " ranges");
          const NeighborList other = build(p, box, chunks);
          CHECK(other.row == one.row);
          CHECK(other.j == one.j);
          CHECK(other.owner == one.owner);
          CHECK(other.base_row == one.base_row);
          CHECK(other.base_j == one.base_j);
          CHECK(other.base_owner == one.base_owner);
        }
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

TEST_CASE("thread partitions: each reaction reaches its partner once, through a ghost where the "
          "partner is another thread's", "[dem][neighbor]") {
  Particles p = scatter(300, 90, 12.0, 5.5, 4.0, 5u);
  const Box box{12.0, 5.5};
  sort_by_cell(p, box);
  const int nf = p.n_flow, n = static_cast<int>(p.size());
  for (int threads : {1, 2, 3}) {
    INFO(threads << " threads");
    NeighborBuilder b;
    b.prepare(p, p.x.data(), p.y.data(), p.z.data(), box, skin, threads);
    for (int r = 0; r < b.ranges(); ++r) b.rows(r);
    NeighborList l;
    b.finish(true, threads, l);
    b.finish_owners(l);
    for (const auto* bounds : {&l.part, &l.kick_part}) {
      REQUIRE(static_cast<int>(bounds->size()) == threads + 1);
      CHECK(bounds->front() == 0);
      CHECK(bounds->back() == nf);
      for (int t = 0; t < threads; ++t) CHECK((*bounds)[t] <= (*bounds)[t + 1]);
    }
    // The force loop's shares: equal in its weight (slots, a quarter per row, one per wall
    // candidate) to within one row's largest weight.
    auto weight = [&](int i) {
      return (l.row[i + 1] - l.row[i]) + (l.base_row[i + 1] - l.base_row[i]) + 0.25 +
             (p.z[i] < p.radius[i] + skin ? 1.0 : 0.0);
    };
    double total = 0.0;
    for (int i = 0; i < nf; ++i) total += weight(i);
    for (int t = 0; t < threads; ++t) {
      double share = 0.0;
      for (int i = l.part[t]; i < l.part[t + 1]; ++i) share += weight(i);
      CHECK(std::fabs(share - total / threads) <= 2.0 * max_row + 1.25);
    }
    // Owners.
    for (int i = 0; i < nf; ++i) {
      for (int k = l.row[i]; k < l.row[i + 1]; ++k) CHECK(l.owner[k] == i);
      for (int k = l.base_row[i]; k < l.base_row[i + 1]; ++k) CHECK(l.base_owner[k] == i);
    }
    // Each slot's reaction: the partner itself in the row's own range, else a ghost of the
    // row's thread's block, each ghost used by one slot only, numbered in slot order.
    std::vector<int> used(l.n_ghost(), 0);
    for (int t = 0; t < threads; ++t)
      for (int i = l.part[t]; i < l.part[t + 1]; ++i)
        for (int k = l.row[i]; k < l.row[i + 1]; ++k) {
          const int j = l.j[k], w = l.write[k];
          if (j < l.part[t + 1]) {
            CHECK(w == j);
          } else {
            const int g = w - n;
            REQUIRE((g >= l.ghost_part[t] && g < l.ghost_part[t + 1]));
            CHECK(l.ghost_target[g] == j);
            ++used[g];
          }
        }
    for (int g = 0; g < l.n_ghost(); ++g) CHECK(used[g] == 1);
    if (threads == 1) CHECK(l.n_ghost() == 0);
    if (threads > 1) CHECK(l.n_ghost() > 0);  // the scene's ranges share a boundary
    // Every ghost summed once, by the kick range that holds its partner, in ghost order.
    std::vector<int> summed(l.n_ghost(), 0);
    for (int t = 0; t < threads; ++t)
      for (int q = l.ghost_apply_part[t]; q < l.ghost_apply_part[t + 1]; ++q) {
        const int g = l.ghost_apply[q];
        ++summed[g];
        CHECK(l.ghost_target[g] >= l.kick_part[t]);
        CHECK(l.ghost_target[g] < l.kick_part[t + 1]);
        if (q > l.ghost_apply_part[t]) CHECK(g > l.ghost_apply[q - 1]);
      }
    for (int g = 0; g < l.n_ghost(); ++g) CHECK(summed[g] == 1);
    // Wall candidates: exactly those within the skin of the floor, by the force loop's ranges.
    std::vector<int> wall;
    for (int i = 0; i < nf; ++i)
      if (p.z[i] < p.radius[i] + skin) wall.push_back(i);
    CHECK(l.wall == wall);
    for (int t = 0; t < threads; ++t)
      for (int q = l.wall_part[t]; q < l.wall_part[t + 1]; ++q) {
        CHECK(l.wall[q] >= l.part[t]);
        CHECK(l.wall[q] < l.part[t + 1]);
      }
  }
}
