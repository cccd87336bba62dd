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

bool binnable(KernelKind kernel, double width, double dz) {
  return with_kernel(kernel, width, [&](const auto& k) { return BinnedPoints::applies(k, dz); });
}

SampleCost sample_cost(const CgParams& p, double items, double nz, double dz, int threads) {
  const double support = 2.0 * kernel_cutoff(p.kernel, p.width) / dz;
  const double samplers = std::max(threads, 1);
  // All samplers together: the direct route's span per item, or each sampler's every node against
  // its support's cells (every sampler evaluates its own bins on the whole grid).
  const double direct = direct_point_node_s * items * (support + 2.0);
  const double binned = binned_node_cell_s * nz * support * samplers;
  SampleCost c;
  c.binned = binnable(p.kernel, p.width, dz) && binned < direct;
  const double route = c.binned ? binned : direct;
  c.seconds = (item_s * items + route) / samplers;
  c.terms = route / direct_point_node_s;
  return c;
}

}  // namespace sift::cg
