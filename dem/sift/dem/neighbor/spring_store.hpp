#pragma once
// Tangential springs keyed by the pair's public ids, so that history survives a neighbour-list
// rebuild (slots are renumbered) and a checkpoint (slots are not stored). A spring belongs to an
// oriented pair: xi_ji = -xi_ij exactly, so flipping the orientation is exact.
#include <vector>

namespace sift::dem {

class SpringStore {
 public:
  // Collect (id_i, id_j, xi oriented for i) records, then call finish(n_ids) once.
  void add(int id_i, int id_j, double x, double y, double z) {
    if (id_i < id_j) {
      rec_.push_back({id_i, id_j, x, y, z});
    } else {
      rec_.push_back({id_j, id_i, -x, -y, -z});
    }
  }

  void finish(int n_ids) {
    start_.assign(n_ids + 1, 0);
    for (const auto& r : rec_) ++start_[r.lo + 1];
    for (int k = 0; k < n_ids; ++k) start_[k + 1] += start_[k];
    sorted_.resize(rec_.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (const auto& r : rec_) sorted_[fill[r.lo]++] = r;
  }

  // The spring of the oriented pair (id_i, id_j), or false if it has none.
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

  void clear() { rec_.clear(); }

 private:
  struct Record {
    int lo, hi;
    double x, y, z;
  };
  std::vector<Record> rec_, sorted_;
  std::vector<int> start_;
};

}  // namespace sift::dem
