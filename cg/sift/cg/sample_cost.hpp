#pragma once
// What one coarse-graining sample costs, and which of the two routes for point terms is cheaper
// (moments.cpp: evaluated point by point over its support, or binned by cell and evaluated once
// per node, binned_points.hpp).
//
// Why a choice: both routes scale with the support's 2c/dz nodes, the direct one once per point,
// the binned one once per node. Binning is a few times cheaper on the default grid (cutoff 2 d_s,
// dz = 0.1 d_s: 40 cells per node, about 200 nodes against 30 000 particles and contacts), but
// quadratic in 1/dz: at dz = 0.005 on the paper frame it took 265 ms a sample against 64 ms
// direct, and at dz = 0.001 about 20 s. Measured with bench/cg_cost on the synthetic paper frame
// (Zen 3, 2026-12-17, docs/performance.md "Binned or direct"): a binned node costs about 82 ns per
// cell of its support (every channel, 6 powers), a direct point about 2.6 ns per node of its span,
// and either route about 60 ns per particle or contact besides. The route is chosen per sample from
// the frame's counts, so it is the same on every rerun of one run (frames are deterministic).
#include "sift/cg/cg_params.hpp"

namespace sift::cg {

struct SampleCost {
  bool binned = false;    // the cheaper route (binned only where the kernel and grid allow it)
  double seconds = 0.0;   // estimated wall time of one sample on the calibration host
  double terms = 0.0;     // kernel terms: direct point-nodes, or binned node-cells x their weight
};

// `items`: particles (base included) plus contacts of a frame; `nz`: profile nodes. Each of
// `threads` samplers takes its share of the items and, binned, evaluates every node.
SampleCost sample_cost(const CgParams& p, double items, double nz, int threads);

// Whether binning applies at all: the kernel has polynomial halves and c/dz is whole.
bool binnable(const CgParams& p);

}  // namespace sift::cg
