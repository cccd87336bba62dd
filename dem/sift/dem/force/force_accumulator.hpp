#pragma once
// Where the pair loop sums forces and torques: one 64-byte record per entry (the particles,
// then the ghost entries of neighbor_list.hpp), (f_x, f_y, f_z, 0, t_x, t_y, t_z, 0). A
// partner's reaction is then two vector updates in one cache line instead of six scalar ones in
// six (force/contact_scatter.hpp). The engine copies the sums into Particles' arrays once they
// are complete (own range, after the ghosts are added), so the rest of the engine sees arrays.
#include "sift/dem/force/aligned_allocator.hpp"

#include <cstddef>
#include <vector>

namespace sift::dem {

class ForceAccumulator {
 public:
  static constexpr int stride = 8;   // doubles per record
  static constexpr int torque = 4;   // offset of the torque in a record

  // Room for n records (all zero if the size changes; kept otherwise).
  void resize(std::size_t n) {
    if (records_.size() != stride * n) records_.assign(stride * n, 0.0);
  }
  double* data() { return records_.data(); }  // 64-byte aligned
  double* record(int k) { return records_.data() + stride * static_cast<std::ptrdiff_t>(k); }

 private:
  std::vector<double, AlignedAllocator<double, 64>> records_;
};

}  // namespace sift::dem
