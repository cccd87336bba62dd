#pragma once
// Positions and radii packed per particle, (x, y, z, a) in one 32-byte record, for the pair
// loop's first pass: a partner's record is one aligned vector load (one cache line) instead of
// four loads from four arrays (force/touching_batch.hpp). A copy of Particles' x, y, z and
// radius, refreshed where those change: by the drift itself (kick_drift, each thread its own
// range) and when the lists are built (all particles, after the re-sort).
#include "sift/dem/force/aligned_allocator.hpp"
#include "sift/dem/particles.hpp"

#include <cstddef>
#include <vector>

namespace sift::dem {

class PackedPositions {
 public:
  // Room for n particles (contents undefined until pack()); keeps the buffer if n is unchanged.
  void resize(std::size_t n) {
    if (records_.size() != 4 * n) records_.assign(4 * n, 0.0);
  }
  // Records [begin, end) from p.
  void pack(const Particles& p, int begin, int end) {
    double* __restrict q = records_.data();
    for (int i = begin; i < end; ++i) {
      q[4 * i] = p.x[i];
      q[4 * i + 1] = p.y[i];
      q[4 * i + 2] = p.z[i];
      q[4 * i + 3] = p.radius[i];
    }
  }
  const double* data() const { return records_.data(); }  // 32-byte aligned
  double* data() { return records_.data(); }

 private:
  std::vector<double, AlignedAllocator<double, 32>> records_;  // every record 32-byte aligned
};

}  // namespace sift::dem
