#pragma once
// Tangential springs keyed by a pair of particle keys, so that history survives a neighbour-list
// rebuild (slots are renumbered) and a checkpoint (slots are not stored). The engine keys them
// by the particles' internal indices after the rebuild's re-sort (so the new rows read the store
// in order) and converts a checkpoint's ids to those. A spring belongs to an oriented pair:
// xi_ji = -xi_ij exactly, so flipping the orientation is exact.
#include <algorithm>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "sift/dem/parallel/thread_private.hpp"

namespace sift::dem {

// Records are collected in shards, one per thread, so that threads can add at once; a pair is
// unique, so where it was added does not matter. The buffers keep their capacity from one
// rebuild to the next (a rebuild every ~30 steps would otherwise fault their pages in anew).
class SpringStore {
 public:
  struct Record {
    int lo, hi;        // the pair's keys, lo < hi
    double x, y, z;    // the spring, oriented for lo
  };

  // Empties the store into `shards` empty shards; then add, then finish(n_ids) once.
  void reset(int shards) {
    shards_.resize(shards);
    for (int k = 0; k < shards; ++k) clear(k);
  }
  // Empties one shard (its thread may do so while others add to theirs).
  void clear(int shard) { shards_[shard].size = 0; }

  // Collect (key_i, key_j, xi oriented for i) records; one thread per shard at a time.
  void add(int shard, int id_i, int id_j, double x, double y, double z) {
    reserve(shard, 1);
    add_if(shard, true, id_i, id_j, x, y, z);
  }
  // Room for `more` records of add_if in a shard.
  void reserve(int shard, std::size_t more) { shards_[shard].reserve(more); }
  // add, where `keep`; within room made by reserve. The record is written either way and
  // counted only where kept: the engine saves the springs of the touching pairs, about half of
  // the listed ones and at random, and a branch per pair mispredicted half the time.
  void add_if(int shard, bool keep, int id_i, int id_j, double x, double y, double z) {
    Shard& s = shards_[shard];
    const bool flip = id_j < id_i;
    const double sign = flip ? -1.0 : 1.0;  // -x exactly
    s.records[s.size] = {flip ? id_j : id_i, flip ? id_i : id_j, sign * x, sign * y, sign * z};
    s.size += keep;
  }

  void finish(int n_ids) {  // keys in [0, n_ids)
    start_.assign(n_ids + 1, 0);
    std::size_t n = 0;
    for (const auto& s : shards_) {
      n += s.size;
      for (const Record& r : s.view()) ++start_[r.lo + 1];
    }
    for (int k = 0; k < n_ids; ++k) start_[k + 1] += start_[k];
    sorted_.resize(n);
    fill_.assign(start_.begin(), start_.end() - 1);
    for (const auto& s : shards_)
      for (const Record& r : s.view()) sorted_[fill_[r.lo]++] = r;
  }

  // The springs whose lower key is `key` (after finish), each oriented for it.
  std::span<const Record> of(int key) const {
    return {sorted_.data() + start_[key], sorted_.data() + start_[key + 1]};
  }

 private:
  // A buffer that is not cleared when it grows or empties (its records are trivial and written
  // before they are read), one thread's, apart from the others'.
  struct alignas(thread_private_alignment) Shard {
    std::unique_ptr<Record[]> records;
    std::size_t size = 0, capacity = 0;
    void reserve(std::size_t more) {
      if (size + more <= capacity) return;
      const std::size_t grown = std::max(size + more, 2 * capacity);
      std::unique_ptr<Record[]> bigger(new Record[grown]);
      std::copy(records.get(), records.get() + size, bigger.get());
      records = std::move(bigger);
      capacity = grown;
    }
    std::span<const Record> view() const { return {records.get(), size}; }
  };
  std::vector<Shard> shards_;
  std::vector<Record> sorted_;
  std::vector<int> start_, fill_;
};

}  // namespace sift::dem
