#pragma once
// Tangential springs keyed by a pair of particle keys, so that history survives a neighbour-list
// rebuild (slots are renumbered) and a checkpoint (slots are not stored). The engine keys them
// by the particles' internal indices after the rebuild's re-sort (so the new rows read the store
// in order) and converts a checkpoint's ids to those. A spring belongs to an oriented pair:
// xi_ji = -xi_ij exactly, so flipping the orientation is exact.
#include <vector>

#include "sift/dem/parallel/thread_private.hpp"

namespace sift::dem {

// Records are collected in shards, one per thread, so that threads can add at once; a pair is
// unique, so where it was added does not matter. The buffers keep their capacity from one
// rebuild to the next (a rebuild every ~30 steps would otherwise fault their pages in anew).
class SpringStore {
 public:
  // Empties the store into `shards` empty shards; then add, then finish(n_ids) once.
  void reset(int shards) {
    shards_.resize(shards);
    for (int k = 0; k < shards; ++k) clear(k);
  }
  // Empties one shard (its thread may do so while others add to theirs).
  void clear(int shard) { shards_[shard].records.clear(); }

  // Collect (key_i, key_j, xi oriented for i) records; one thread per shard at a time.
  void add(int shard, int id_i, int id_j, double x, double y, double z) {
    if (id_i < id_j) {
      shards_[shard].records.push_back({id_i, id_j, x, y, z});
    } else {
      shards_[shard].records.push_back({id_j, id_i, -x, -y, -z});
    }
  }

  void finish(int n_ids) {  // keys in [0, n_ids)
    start_.assign(n_ids + 1, 0);
    std::size_t n = 0;
    for (const auto& s : shards_) {
      n += s.records.size();
      for (const auto& r : s.records) ++start_[r.lo + 1];
    }
    for (int k = 0; k < n_ids; ++k) start_[k + 1] += start_[k];
    sorted_.resize(n);
    fill_.assign(start_.begin(), start_.end() - 1);
    for (const auto& s : shards_)
      for (const auto& r : s.records) sorted_[fill_[r.lo]++] = r;
  }

  // The spring of the oriented pair (key_i, key_j), or false if it has none.
  bool find(int id_i, int id_j, double& x, double& y, double& z) const {
    const bool flip = id_i > id_j;
    const int lo = flip ? id_j : id_i, hi = flip ? id_i : id_j;
    for (int k = start_[lo]; k < start_[lo + 1]; ++k) {
      if (sorted_[k].hi == hi) {
        const double s = flip ? -1.0 : 1.0;
        x = s * sorted_[k].x;
        y = s * sorted_[k].y;
        z = s * sorted_[k].z;
        return true;
      }
    }
    return false;
  }

 private:
  struct Record {
    int lo, hi;
    double x, y, z;
  };
  struct alignas(thread_private_alignment) Shard {  // one thread's, apart from the others'
    std::vector<Record> records;
  };
  std::vector<Shard> shards_;
  std::vector<Record> sorted_;
  std::vector<int> start_, fill_;
};

}  // namespace sift::dem
