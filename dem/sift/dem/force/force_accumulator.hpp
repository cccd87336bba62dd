#pragma once
// Where the pair loop sums forces and torques: one 64-byte record per entry (the particles,
// then the ghost entries of neighbor_list.hpp), (f_x, f_y, f_z, 0, t_x, t_y, t_z, 0). A
// partner's reaction is then two vector updates in one cache line instead of six scalar ones in
// six (force/contact_scatter.hpp). Inside Engine::advance the kicks read the sums here (and set
// each record to the next step's start, the body force); after the last step the engine copies
// them into Particles' arrays (own range, after the ghosts are added), which the rest of the
// engine sees.
#include "sift/dem/force/aligned_allocator.hpp"

#include <cstddef>
#include <vector>

namespace sift::dem {

class ForceAccumulator {
 public:
  static constexpr int stride = 8;   // doubles per record
  static constexpr int torque = 4;   // offset of the torque in a record

  // Room for n records. The pair loop sets every record it sums into before it sums (the
  // particles' own and the ghosts', each step), so a resize keeps what was there and zeroes only
  // new records: the ghosts' count changes at nearly every build, and clearing all records then
  // (half a megabyte on the soft paper scene) was 17 us of the build's serial part.
  void resize(std::size_t n) { records_.resize(stride * n, 0.0); }
  // A record's start before the pair loop sums into it: the body force m g, no torque.
  static void set_body_force(double* r, double m, double gx, double gy, double gz) {
    r[0] = m * gx, r[1] = m * gy, r[2] = m * gz, r[3] = 0.0;
    r[4] = r[5] = r[6] = r[7] = 0.0;
  }
  double* data() { return records_.data(); }  // 64-byte aligned
  double* record(int k) { return records_.data() + stride * static_cast<std::ptrdiff_t>(k); }

 private:
  std::vector<double, AlignedAllocator<double, 64>> records_;
};

}  // namespace sift::dem
