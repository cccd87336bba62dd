#include "sift/dem/neighbor/neighbor_list.hpp"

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
  double z_min = 0.0, z_max = 0.0;
  if (p.size() > 0) z_min = z_max = zr[0];
  for (std::size_t k = 0; k < p.size(); ++k) {
    z_min = std::min(z_min, zr[k]);
    z_max = std::max(z_max, zr[k]);
  }
  return CellGrid::fit(box.length, box.width, z_min, z_max, cutoff);
}

// Particles [first, last) binned by cell: CSR start per cell and the members in index order.
void bin(const CellGrid& g, const double* xr, const double* yr, const double* zr, int first,
         int last, std::vector<int>& start, std::vector<int>& members) {
  start.assign(g.size() + 1, 0);
  for (int k = first; k < last; ++k) ++start[g.cell(xr[k], yr[k], zr[k]) + 1];
  for (int c = 0; c < g.size(); ++c) start[c + 1] += start[c];
  members.resize(last - first);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int k = first; k < last; ++k) members[fill[g.cell(xr[k], yr[k], zr[k])]++] = k;
}

}  // namespace

CellOrder cell_order(const Particles& p, Box box, double cutoff) {
  CellOrder o;
  o.grid = grid_for(p, p.z.data(), box, cutoff);
  bin(o.grid, p.x.data(), p.y.data(), p.z.data(), 0, p.n_flow, o.start, o.order);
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
    bin(grid_, xr, yr, zr, 0, nf, fstart_, fmem_);
    sorted_ = true;
    for (int m = 0; m < nf && sorted_; ++m) sorted_ = fmem_[m] == m;
  }
  bin(grid_, xr, yr, zr, nf, n, bstart_, bmem_);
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
    for (int a = 0; a < mx; ++a)
      for (int b = 0; b < my; ++b) {
        // The cells z0..z1 of this column are one index range (z fastest), and the flowing
        // particles are sorted by cell (Engine::sort_for_rebuild), so their members are the
        // indices [fstart_[c0], fstart_[c1 + 1]): one run. The half list wants j > i only, so a
        // run starts above i (with the particles sorted by cell, the columns below i's are
        // skipped whole: half the distance tests are never made).
        const int c0 = g.index(ax[a], ay[b], z0), c1 = g.index(ax[a], ay[b], z1);
        if (sorted_) {
          const int m0 = std::max(fstart_[c0], i + 1), m1 = fstart_[c1 + 1];
          if (m0 < m1) n = near_run(i, m0, m1, out.hit, cand, n);
        } else {
          for (int m = fstart_[c0]; m < fstart_[c1 + 1]; ++m)
            if (fmem_[m] > i && near(fmem_[m])) {
              if (static_cast<int>(cand.size()) <= n) cand.resize(2 * n + 1);
              cand[n++] = fmem_[m];
            }
        }
        // Base partners in this fixed cell order (the order of their force sums).
        for (int m = bstart_[c0]; m < bstart_[c1 + 1]; ++m)
          if (near(bmem_[m])) out.base_j.push_back(bmem_[m]);
      }
    // Ascending partner index: the partner's data is then read in memory order.
    std::sort(cand.begin(), cand.begin() + n);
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

  // Equal shares of a per-row weight: bounds[t] is the first row of share t.
  auto split = [&](std::vector<int>& bounds, auto&& weight) {
    bounds.assign(threads + 1, nf);
    bounds[0] = 0;
    double total = 0.0;
    for (int i = 0; i < nf; ++i) total += weight(i);
    double done = 0.0;
    int t = 1;
    for (int i = 0; i < nf && t < threads; ++i) {
      done += weight(i);
      if (done >= total * t / threads) bounds[t++] = i + 1;
    }
  };
  auto wall_candidate = [&](int i) { return floor_wall && zr[i] < p.radius[i] + skin; };
  threads = std::max(1, threads);
  // The force loop's work: its slots, with a little for each row and each wall candidate.
  // Weights measured on the soft paper state (perf, Zen 5): a row's own cost about a quarter of
  // a slot's.
  split(out.part, [&](int i) {
    return (out.row[i + 1] - out.row[i]) + (out.base_row[i + 1] - out.base_row[i]) + 0.25 +
           (wall_candidate(i) ? 1.0 : 0.0);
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
    std::vector<int> ghosts_at(nf, 0);
    for (int target : out.ghost_target) ++ghosts_at[target];
    split(out.kick_part, [&](int i) { return 1.0 + ghosts_at[i]; });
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

void NeighborBuilder::finish_owners(NeighborList& out) const {
  std::size_t ns = 0, nb = 0;
  for (const Range& r : range_) ns += r.j.size(), nb += r.base_j.size();
  out.owner.resize(ns);
  out.base_owner.resize(nb);
  int* __restrict owner = out.owner.data();
  int* __restrict base_owner = out.base_owner.data();
  for (const Range& r : range_)
    for (std::size_t k = 0; k < r.row_len.size(); ++k) {
      const int i = r.first + static_cast<int>(k);
      for (int m = 0; m < r.row_len[k]; ++m) *owner++ = i;
      for (int m = 0; m < r.base_len[k]; ++m) *base_owner++ = i;
    }
  // The springs are the caller's to set, every slot (the engine restores them, zero where a
  // pair has none, each thread its own rows): no serial pass clears them here.
  for (auto* xi : {&out.xi_x, &out.xi_y, &out.xi_z}) xi->resize(ns);
  for (auto* xi : {&out.bxi_x, &out.bxi_y, &out.bxi_z}) xi->resize(nb);
}

}  // namespace sift::dem
