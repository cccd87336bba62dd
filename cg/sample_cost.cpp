#include "sift/cg/sample_cost.hpp"

#include <algorithm>
#include <cmath>

#include "sift/cg/binned_points.hpp"
#include "sift/cg/kernels/kernel.hpp"

namespace sift::cg {

namespace {
// Calibration (sample_cost.hpp): seconds per binned node-cell, per direct point-node and per item.
constexpr double binned_node_cell_s = 82e-9;
constexpr double direct_point_node_s = 2.6e-9;
constexpr double item_s = 60e-9;
}  // namespace

bool binnable(const CgParams& p) {
  return with_kernel(p.kernel, p.width,
                     [&](const auto& k) { return BinnedPoints::applies(k, p.dz); });
}

SampleCost sample_cost(const CgParams& p, double items, double nz, int threads) {
  const double support = 2.0 * kernel_cutoff(p.kernel, p.width) / p.dz;
  const double per_thread = items / std::max(threads, 1);
  // Per sampler: the direct route's span per item, or every node against its support's cells.
  const double direct = direct_point_node_s * per_thread * (support + 2.0);
  const double binned = binned_node_cell_s * nz * support;
  SampleCost c;
  c.binned = binnable(p) && binned < direct;
  c.seconds = item_s * per_thread + (c.binned ? binned : direct);
  c.terms = (c.binned ? binned : direct) / direct_point_node_s;
  return c;
}

}  // namespace sift::cg
