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
// (Zen 3, 2026-12-17, docs/performance.md "Binned or point by point"): a binned node costs about 82 ns per
// cell of its support (every channel, 6 powers), a direct point about 2.6 ns per node of its span,
// and either route about 60 ns per particle or contact besides. The route is chosen per sample from
// the frame's counts, the grid and the sampler count, so it is the same on every rerun of one run
// with as many coarse-graining threads (cg.threads, at most the cores there are); the two routes
// agree to round-off.
#include "sift/cg/cg_params.hpp"

namespace sift::cg {

struct SampleCost {
  bool binned = false;    // the cheaper route (binned only where the kernel and grid allow it)
  double seconds = 0.0;   // estimated wall time of one sample on the calibration host
  double terms = 0.0;     // kernel terms of all samplers: point-nodes, or binned node-cells x 82/2.6
};

// `items`: particles (base included) plus contacts of a frame; `nz` profile nodes `dz` apart;
// `threads`: samplers, each with its share of the items and, binned, every node of the grid (so
// the wall time assumes a core per sampler).
SampleCost sample_cost(const CgParams& p, double items, double nz, double dz, int threads);

// Whether binning applies at all: the kernel has polynomial halves and its cutoff is a whole
// number of dz.
bool binnable(KernelKind kernel, double width, double dz);

}  // namespace sift::cg
