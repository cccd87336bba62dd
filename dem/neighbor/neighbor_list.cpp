#include "sift/dem/neighbor/neighbor_list.hpp"

#include "sift/dem/neighbor/height_range.hpp"

#include "sift/dem/particles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>

namespace sift::dem {
namespace {

double max_radius(const Particles& p) {
  double a = 0.0;
  for (double r : p.radius) a = std::max(a, r);
  return a;
}

CellGrid grid_for(const Particles& p, const double* zr, Box box, double cutoff) {
  const HeightRange z = p.size() > 0 ? height_range(zr, p.size()) : HeightRange{0.0, 0.0};
  return CellGrid::fit(box.length, box.width, z.lo, z.hi, cutoff);
}

// Particles [first, last) binned by cell: CSR start per cell and the members in index order.
// The cells are found once, in a pass of their own that vectorises (cell[k - first]); the
// counts and the placing read them.
void bin(const CellGrid& g, const double* xr, const double* yr, const double* zr, int first,
         int last, std::vector<int>& start, std::vector<int>& members, std::vector<int>& cell) {
  cell.resize(last - first);
  int* __restrict c = cell.data();
  for (int k = first; k < last; ++k) c[k - first] = g.cell(xr[k], yr[k], zr[k]);
  start.assign(g.size() + 1, 0);
  for (int k = 0; k < last - first; ++k) ++start[c[k] + 1];
  for (int q = 0; q < g.size(); ++q) start[q + 1] += start[q];
  members.resize(last - first);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int k = 0; k < last - first; ++k) members[fill[c[k]]++] = first + k;
}

// The m <= 3 values of v in ascending order, into out.
void ascending(const int* v, int m, int* out) {
  for (int k = 0; k < m; ++k) {
    int q = k;
    for (; q > 0 && out[q - 1] > v[k]; --q) out[q] = out[q - 1];
    out[q] = v[k];
  }
}

}  // namespace

void cell_order(const Particles& p, Box box, double cutoff, CellOrder& o) {
  o.grid = grid_for(p, p.z.data(), box, cutoff);
  bin(o.grid, p.x.data(), p.y.data(), p.z.data(), 0, p.n_flow, o.start, o.order, o.cell);
}

CellOrder cell_order(const Particles& p, Box box, double cutoff) {
  CellOrder o;
  cell_order(p, box, cutoff, o);
  return o;
}

void NeighborBuilder::prepare(const Particles& p, const double* xr, const double* yr,
                              const double* zr, Box box, double skin, int ranges,
                              const CellOrder* sorted_by) {
  p_ = &p;
  xr_ = xr, yr_ = yr, zr_ = zr;
  box_ = box;
  skin_ = skin;
  const int nf = p.n_flow, n = static_cast<int>(p.size());
  grid_ = grid_for(p, zr, box, 2.0 * max_radius(p) + skin);
  if (sorted_by && sorted_by->grid == grid_ && static_cast<int>(sorted_by->order.size()) == nf) {
    fstart_ = sorted_by->start;
    fmem_.resize(nf);
    std::iota(fmem_.begin(), fmem_.end(), 0);
    sorted_ = true;
  } else {
    bin(grid_, xr, yr, zr, 0, nf, fstart_, fmem_, scratch_);
    sorted_ = true;
    for (int m = 0; m < nf && sorted_; ++m) sorted_ = fmem_[m] == m;
  }
  bin(grid_, xr, yr, zr, nf, n, bstart_, bmem_, scratch_);
  range_.resize(std::max(1, ranges));
  const int nr = static_cast<int>(range_.size());
  for (int r = 0; r < nr; ++r) {
    range_[r].first = static_cast<int>(static_cast<long long>(nf) * r / nr);
    range_[r].last = static_cast<int>(static_cast<long long>(nf) * (r + 1) / nr);
  }
}

// Within-skin tests of row i against the candidates m in [m0, m1) (contiguous indices, so
// contiguous loads: the loop vectorises without gathers), then a branch-free compaction of
// the hits into cand from position n. Returns the new count. The flags are 8 bytes wide so
// that a vector holds 8 tests (with byte flags GCC picks 64 lanes, longer than any run, and
// the run then goes scalar), and the tests run to a multiple of 8 where the arrays allow:
// GCC 12 has no masked tail, and a run is only about 10 long.
int NeighborBuilder::near_run(int i, int m0, int m1, std::vector<std::int64_t>& hit,
                              std::vector<int>& cand, int n) const {
  const double *__restrict xr = xr_, *__restrict yr = yr_, *__restrict zr = zr_;
  const double* __restrict rad = p_->radius.data();
  const double xi = xr[i], yi = yr[i], zi = zr[i], ai = rad[i], skin = skin_;
  const double L = box_.length, W = box_.width;
  const int len = m1 - m0, padded = (len + 7) & ~7;
  const int tested = m0 + padded <= static_cast<int>(p_->size()) ? padded : len;
  if (static_cast<int>(hit.size()) < tested) hit.resize(2 * tested);
  std::int64_t* __restrict ok = hit.data();
#pragma omp simd
  for (int q = 0; q < tested; ++q) {
    const int m = m0 + q;
    const double s = ai + rad[m] + skin;  // summed as in rows()'s near(): the same lists
    ok[q] = squared_distance(Box::nearest(xi - xr[m], L), Box::nearest(yi - yr[m], W),
                             zi - zr[m]) < s * s;
  }
  if (static_cast<int>(cand.size()) < n + len) cand.resize(2 * (n + len));
  int* __restrict out = cand.data();
  for (int q = 0; q < len; ++q) {
    out[n] = m0 + q;
    n += static_cast<int>(ok[q]);
  }
  return n;
}

void NeighborBuilder::rows(int r) {
  const Particles& p = *p_;
  const double *xr = xr_, *yr = yr_, *zr = zr_;
  const CellGrid& g = grid_;
  const Box box = box_;
  const double skin = skin_;
  Range& out = range_[r];
  out.row_len.clear();
  out.base_len.clear();
  out.j.clear();
  out.base_j.clear();
  out.overflow = -1;
  std::vector<int> cand(4 * max_row);
  for (int i = out.first; i < out.last; ++i) {
    const double xi = xr[i], yi = yr[i], zi = zr[i], ai = p.radius[i];
    int ix, iy, iz;
    g.cell_coords(xi, yi, zi, ix, iy, iz);
    int ax[3], ay[3];
    const int mx = CellGrid::adjacent(ix, g.nx, ax), my = CellGrid::adjacent(iy, g.ny, ay);
    const int z0 = std::max(0, iz - 1), z1 = std::min(g.nz - 1, iz + 1);
    auto near = [&](int k) {
      const double s = ai + p.radius[k] + skin;
      return squared_distance(box.nearest_x(xi - xr[k]), box.nearest_y(yi - yr[k]), zi - zr[k]) <
             s * s;
    };
    int n = 0;
    const std::size_t base_before = out.base_j.size();
    if (sorted_) {
      // The cells z0..z1 of a column are one index range (z fastest), and the flowing
      // particles are sorted by cell (Engine::sort_for_rebuild), so a column's members are the
      // indices [fstart_[c0], fstart_[c1 + 1]): one run. The half list wants j > i only, so a
      // run starts above i (the columns below i's are skipped whole: half the distance tests
      // are never made). The columns in ascending index order give the runs in ascending
      // order, so the row comes out sorted (a sort of each row was a third of this loop).
      int sx[3], sy[3];
      ascending(ax, mx, sx), ascending(ay, my, sy);
      for (int a = 0; a < mx; ++a)
        for (int b = 0; b < my; ++b) {
          const int m0 = std::max(fstart_[g.index(sx[a], sy[b], z0)], i + 1);
          const int m1 = fstart_[g.index(sx[a], sy[b], z1) + 1];
          if (m0 < m1) n = near_run(i, m0, m1, out.hit, cand, n);
        }
    } else {
      for (int a = 0; a < mx; ++a)
        for (int b = 0; b < my; ++b) {
          const int c0 = g.index(ax[a], ay[b], z0), c1 = g.index(ax[a], ay[b], z1);
          for (int m = fstart_[c0]; m < fstart_[c1 + 1]; ++m)
            if (fmem_[m] > i && near(fmem_[m])) {
              if (static_cast<int>(cand.size()) <= n) cand.resize(2 * n + 1);
              cand[n++] = fmem_[m];
            }
        }
      // Ascending partner index: the partner's data is then read in memory order.
      std::sort(cand.begin(), cand.begin() + n);
    }
    // Base partners in the fixed cell order of adjacent() (the order of their force sums).
    for (int a = 0; a < mx; ++a)
      for (int b = 0; b < my; ++b) {
        const int c0 = g.index(ax[a], ay[b], z0), c1 = g.index(ax[a], ay[b], z1);
        for (int m = bstart_[c0]; m < bstart_[c1 + 1]; ++m)
          if (near(bmem_[m])) out.base_j.push_back(bmem_[m]);
      }
    out.j.insert(out.j.end(), cand.begin(), cand.begin() + n);
    out.row_len.push_back(n);
    out.base_len.push_back(static_cast<int>(out.base_j.size() - base_before));
    if (out.overflow < 0 && (out.row_len.back() > max_row || out.base_len.back() > max_row))
      out.overflow = i;
  }
}

void NeighborBuilder::finish(bool floor_wall, int threads, NeighborList& out) {
  const Particles& p = *p_;
  const double* zr = zr_;
  const double skin = skin_;
  const int nf = p.n_flow, n = static_cast<int>(p.size());
  for (const Range& r : range_)
    if (r.overflow >= 0)
      throw std::runtime_error("neighbour list: particle " + std::to_string(p.id[r.overflow]) +
                               " has more than " + std::to_string(max_row) +
                               " partners (collapsed packing)");
  out.row.assign(nf + 1, 0);
  out.base_row.assign(nf + 1, 0);
  out.j.clear();
  out.base_j.clear();
  for (const Range& r : range_) {
    for (int k = 0; k < r.last - r.first; ++k) {
      out.row[r.first + k + 1] = out.row[r.first + k] + r.row_len[k];
      out.base_row[r.first + k + 1] = out.base_row[r.first + k] + r.base_len[k];
    }
    out.j.insert(out.j.end(), r.j.begin(), r.j.end());
    out.base_j.insert(out.base_j.end(), r.base_j.begin(), r.base_j.end());
  }
  const std::size_t ns = out.j.size();

  // Equal shares of an integer per-row weight: bounds[t] is the first row of share t, the first
  // where the running weight reaches t / threads of the total. (Integers: exact sums in
  // one-cycle adds, where a double's running sum was a chain of four-cycle ones.)
  auto split = [&](std::vector<int>& bounds, auto&& weight) {
    bounds.assign(threads + 1, nf);
    bounds[0] = 0;
    std::int64_t total = 0;
    for (int i = 0; i < nf; ++i) total += weight(i);
    std::int64_t done = 0;
    int t = 1;
    for (int i = 0; i < nf && t < threads; ++i) {
      done += weight(i);
      if (done * threads >= total * t) bounds[t++] = i + 1;
    }
  };
  auto wall_candidate = [&](int i) { return floor_wall && zr[i] < p.radius[i] + skin; };
  threads = std::max(1, threads);
  // The force loop's work, in quarters of a slot's: its slots, with a little for each row and
  // each wall candidate. Weights measured on the soft paper state (perf, Zen 5): a row's own
  // cost about a quarter of a slot's.
  split(out.part, [&](int i) {
    return 4 * ((out.row[i + 1] - out.row[i]) + (out.base_row[i + 1] - out.base_row[i])) + 1 +
           (wall_candidate(i) ? 4 : 0);
  });

  // Reactions that leave a thread's range go to ghosts, numbered in slot order. The partners
  // ascend along a row, so those beyond the range are the row's tail (the last range has
  // none): a copy and a short scan per row, where a test per slot took a third of this
  // function's time.
  out.write.resize(ns);
  out.ghost_target.clear();
  out.ghost_part.assign(threads + 1, 0);
  for (int t = 0; t < threads; ++t) {
    const int begin = out.part[t], end = out.part[t + 1];
    std::copy(out.j.begin() + out.row[begin], out.j.begin() + out.row[end],
              out.write.begin() + out.row[begin]);
    if (end < nf)
      for (int i = begin; i < end; ++i) {
        int k = out.row[i + 1];
        while (k > out.row[i] && out.j[k - 1] >= end) --k;
        for (; k < out.row[i + 1]; ++k) {
          out.write[k] = n + out.n_ghost();
          out.ghost_target.push_back(out.j[k]);
        }
      }
    out.ghost_part[t + 1] = out.n_ghost();
  }
  // The per-particle passes: a particle's kick, drift and force copy, and as much again for
  // each ghost sum, whose record comes from the other core's cache (at a quarter of that the
  // thread with the ghosts still came late to the barrier by 4 us a step, soft paper state).
  {
    std::vector<int>& ghosts_at = scratch_;
    ghosts_at.assign(nf, 0);
    for (int target : out.ghost_target) ++ghosts_at[target];
    split(out.kick_part, [&](int i) { return 1 + ghosts_at[i]; });
  }
  out.ghost_apply_part.assign(threads + 1, 0);
  auto kick_owner = [&](int i) {
    return static_cast<int>(std::upper_bound(out.kick_part.begin(), out.kick_part.end(), i) -
                            out.kick_part.begin()) - 1;
  };
  for (int target : out.ghost_target) ++out.ghost_apply_part[kick_owner(target) + 1];
  for (int t = 0; t < threads; ++t) out.ghost_apply_part[t + 1] += out.ghost_apply_part[t];
  out.ghost_apply.resize(out.ghost_target.size());
  {
    std::vector<int> fill(out.ghost_apply_part.begin(), out.ghost_apply_part.end() - 1);
    for (int gidx = 0; gidx < out.n_ghost(); ++gidx)
      out.ghost_apply[fill[kick_owner(out.ghost_target[gidx])]++] = gidx;
  }

  out.wall.clear();
  out.wall_part.assign(threads + 1, 0);
  if (floor_wall) {
    for (int i = 0; i < nf; ++i)
      if (wall_candidate(i)) out.wall.push_back(i);
    // wall is sorted by row, so each thread's candidates form one block.
    for (int t = 0; t < threads; ++t)
      out.wall_part[t + 1] = static_cast<int>(
          std::lower_bound(out.wall.begin(), out.wall.end(), out.part[t + 1]) - out.wall.begin());
  }
}

namespace {
// The owner of a row's slots, as one 8-wide store and a move by the row's length (the next
// row's store overwrites what this one wrote past its end). A loop per row whose trip count
// changes from row to row (0-8 slots) mispredicted its exit about once a row: 60 us a build on
// the soft paper state, 27 000 slots. `out` must have room for 8 slots past the last row's.
constexpr int owner_store = 8;
inline int* put_owner(int* __restrict out, int i, int len) {
  for (int q = 0; q < owner_store; ++q) out[q] = i;
  for (int q = owner_store; q < len; ++q) out[q] = i;  // rows longer than 8: few
  return out + len;
}
}  // namespace

void NeighborBuilder::finish_owners(NeighborList& out) const {
  std::size_t ns = 0, nb = 0;
  for (const Range& r : range_) ns += r.j.size(), nb += r.base_j.size();
  out.owner.resize(ns + owner_store);
  out.base_owner.resize(nb + owner_store);
  int* owner = out.owner.data();
  int* base_owner = out.base_owner.data();
  for (const Range& r : range_)
    for (std::size_t k = 0; k < r.row_len.size(); ++k) {
      const int i = r.first + static_cast<int>(k);
      owner = put_owner(owner, i, r.row_len[k]);
      base_owner = put_owner(base_owner, i, r.base_len[k]);
    }
  out.owner.resize(ns);  // the slack goes; the capacity stays for the next build
  out.base_owner.resize(nb);
  // The springs are the caller's to set, every slot (the engine restores them, zero where a
  // pair has none, each thread its own rows): no serial pass clears them here.
  for (auto* xi : {&out.xi_x, &out.xi_y, &out.xi_z}) xi->resize(ns);
  for (auto* xi : {&out.bxi_x, &out.bxi_y, &out.bxi_z}) xi->resize(nb);
}

}  // namespace sift::dem
