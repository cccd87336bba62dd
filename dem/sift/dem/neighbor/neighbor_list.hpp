#pragma once
// Verlet neighbour lists with a skin, built from linked cells and kept while no pair can have
// closed the gap unseen: relative to the mean flow, see FlowReference.
//
// Two lists, both with rows over the flowing particles (internal order):
//  - pairs: the half list of flowing partners j > i, with their tangential springs;
//  - base:  the fixed base partners of i, with their springs (base-base pairs never exist).
// Springs live in flat arrays parallel to the partner index, so the pair loop streams them.
//
// Threads own contiguous row ranges [part[t], part[t+1]) in the force loop, balanced by the
// loop's work (slots). The force on the partner j of a pair goes to j itself when j is in the
// same range (the row owner is the only writer there), otherwise to a ghost entry of the owning
// thread's private block. After the loop come the per-particle passes (the ghosts' sums, the
// kick and the drift) over other ranges, [kick_part[t], kick_part[t+1]), balanced by particles
// and ghost sums: each phase between two barriers has its own balance, since a split that
// balances the sum of both phases leaves a thread waiting in one of them (on the soft paper
// state, 2 threads: the wait at the barrier after the per-particle passes fell from 4.4-5.4 to
// 1.3-2.3 us a step, +1.5% in all). Each thread adds the ghosts aimed at its kick range in
// ghost order. Sums therefore happen in a fixed order for a given thread count: results are
// bitwise deterministic, with no atomics.
#include "sift/dem/box.hpp"
#include "sift/dem/neighbor/cell_grid.hpp"
#include "sift/dem/parallel/thread_private.hpp"

#include <cstdint>
#include <vector>

namespace sift::dem {

struct Particles;

// Rows longer than this are refused when the list is built: even at the densest packing a
// particle has far fewer partners within d_l + skin; more means the packing has collapsed.
inline constexpr int max_row = 96;

struct NeighborList {
  // Flowing-flowing half list.
  std::vector<int> row;         // n_flow + 1
  std::vector<int> owner;       // per slot: its row (the pair loop sweeps slots of many rows)
  std::vector<int> j;           // partner, internal index
  std::vector<int> write;       // where the partner's reaction goes: j, or n_total + ghost
  std::vector<double> xi_x, xi_y, xi_z;
  // Flowing-base list.
  std::vector<int> base_row;    // n_flow + 1
  std::vector<int> base_owner;
  std::vector<int> base_j;
  std::vector<double> bxi_x, bxi_y, bxi_z;
  // Flowing particles that may touch the floor wall before the next build (z < a + skin).
  std::vector<int> wall;
  std::vector<int> wall_part;   // threads + 1 offsets into wall
  // Threads and ghosts.
  std::vector<int> part;        // threads + 1 row boundaries of the force loop
  std::vector<int> kick_part;   // threads + 1 particle boundaries of the per-particle passes
  std::vector<int> ghost_target;       // per ghost entry: the particle it belongs to
  std::vector<int> ghost_part;         // threads + 1: each thread's own block of ghost entries
  std::vector<int> ghost_apply;        // ghost entries grouped by the target's kick range
  std::vector<int> ghost_apply_part;   // threads + 1 offsets into ghost_apply

  int n_ghost() const { return static_cast<int>(ghost_target.size()); }
  std::size_t n_slots() const { return j.size(); }
};

// Sort key for spatial reordering: each flowing particle's cell in a grid of the given cutoff.
// `order` is the permutation (new position k holds old particle order[k]) by counting sort,
// stable; `start` the cells' first positions in it (CSR, grid.size() + 1 entries), which is the
// particles' binning once they are in that order.
// The partner search takes its contiguous path only where this grid is NeighborBuilder's own
// (cutoff = 2 a_max + skin): true for the engine's scenes with large particles; a one-species
// scene with size_ratio != 1 sorts in a coarser grid and takes the per-member path (slower,
// the same lists). Making the two grids one changes such scenes' particle order, and so their
// round-off, which flips the one-species control test (quick case at 24 deg, at the arrest
// threshold) from steady to arrested: left for when that test has a robustly flowing scene.
struct CellOrder {
  CellGrid grid;
  std::vector<int> start, order;
  std::vector<int> cell;  // each particle's cell, in the order before the sort
};
CellOrder cell_order(const Particles& p, Box box, double cutoff);
// The same into o, whose buffers keep their capacity from one rebuild to the next.
void cell_order(const Particles& p, Box box, double cutoff, CellOrder& o);

// Builds both lists in three phases, so that the threads of a parallel region share the
// expensive middle one: prepare (bin the particles, one thread), rows (the partners of a range
// of rows, any thread, disjoint ranges at once), finish (concatenate the ranges, thread
// partition, ghosts, wall candidates; one thread, while another may run finish_owners). The
// lists do not depend on how the rows were split into ranges: bitwise the same for any thread
// count.
class NeighborBuilder {
 public:
  // xr, yr, zr: reference positions (wrapped, internal order); they must outlive rows().
  // sorted_by: the re-sort that put the flowing particles in their present order, if any; where
  // its grid is this build's, its cell starts are their binning, and they are not binned again.
  void prepare(const Particles& p, const double* xr, const double* yr, const double* zr, Box box,
               double skin, int ranges, const CellOrder* sorted_by = nullptr);
  int ranges() const { return static_cast<int>(range_.size()); }
  // The rows of range r (of ranges()): [n_flow r / ranges, n_flow (r + 1) / ranges).
  void rows(int r);
  // The rows joined, thread partitions, ghosts, wall candidates. Throws std::runtime_error for
  // a row longer than max_row (a collapsed packing).
  void finish(bool floor_wall, int threads, NeighborList& out);
  // The slots' owners, and the springs sized but not set: the caller sets every slot
  // afterwards (the engine restores the history and zeroes the rest, each thread its own
  // rows). It writes only those members of out, so another thread may run it during finish().
  void finish_owners(NeighborList& out) const;

 private:
  struct alignas(thread_private_alignment) Range {  // one thread's, apart from the others'
    std::vector<int> row_len, base_len, j, base_j;
    std::vector<std::int64_t> hit;  // scratch of the distance tests
    int first = 0, last = 0;
    int overflow = -1;  // the first row longer than max_row, or -1
  };
  const Particles* p_ = nullptr;
  const double *xr_ = nullptr, *yr_ = nullptr, *zr_ = nullptr;
  Box box_;
  double skin_ = 0.0;
  int near_run(int i, int m0, int m1, std::vector<std::int64_t>& hit, std::vector<int>& cand,
               int n) const;

  CellGrid grid_;
  std::vector<int> fstart_, fmem_, bstart_, bmem_;
  std::vector<int> scratch_;  // prepare: the cells of bin(); finish: ghosts per particle
  bool sorted_ = false;  // fmem_ is the identity: flowing particles are in cell order
  std::vector<Range> range_;
};


}  // namespace sift::dem
