#pragma once
// Time averages of the coarse-grained fields over windows, accumulated on the fly: the DEM loop
// (or `sift cg` reading stored frames) hands over one Frame per sample and nothing is kept but
// running sums, so both paths give the same result to round-off for the same samples.
//
// Windows (DESIGN §3, §6): transient windows [t, t + length] for t = start, start + length, ...
// while t <= stop (none when stop < start), then the steady window [steady_t0, steady_t1] (if
// t1 > t0). Windows are closed intervals, matched with a tolerance of 1e-6 sample intervals, so a
// sample on a shared boundary belongs to both neighbours; overlapping windows are allowed.
//
// Means: the linear moments (moments.hpp) are averaged over a window's samples and the fields are
// derived from the means (velocity mass-weighted, kinetic stress including temporal fluctuations).
// Standard errors by block averaging: each window is cut into `blocks` equal time blocks, the
// fields are derived from each block's mean moments, and se = std(block fields) / sqrt(nb) over
// the nb blocks that received samples; NaN when nb < 2.
#include <optional>
#include <vector>

#include "sift/h5/h5.hpp"

#include "sift/cg/fields.hpp"
#include "sift/cg/frame.hpp"
#include "sift/cg/moments.hpp"
#include "sift/cg/profile_grid.hpp"
#include "sift/cg/cg_params.hpp"

namespace sift::cg {

struct TimeWindow {
  double t0 = 0.0;
  double t1 = 0.0;
  bool steady = false;
};

// The windows a CgParams asks for, in output order (transient by start time, then steady).
std::vector<TimeWindow> make_windows(const CgParams& params);

struct CgWindowResult {
  TimeWindow window;
  long samples = 0;             // frames averaged
  int blocks_used = 0;          // blocks with at least one sample (the se's degrees of freedom + 1)
  CgFields mean;                // zeros when samples == 0
  CgFields se;                  // NaN where blocks_used < 2
  std::vector<CgFields> blocks; // fields of each block with samples (for errors of fitted values)
};

// Doubles an accumulator holds per profile node and window by the end of a run: every block's
// moment sums (kept for checkpoints) and fields (kept for the errors of fitted values), and the
// window's mean and standard errors. What `sift check` bounds (limits.max_profile_values).
constexpr double held_values_per_node_window(int blocks) {
  return blocks * static_cast<double>(Moments::linear_channels + CgFields::values_per_node) +
         2.0 * CgFields::values_per_node;
}

class CgAccumulator {
 public:
  // Grid from CgParams::z_min/z_max if set, else from the first frame added (make_grid).
  explicit CgAccumulator(const CgParams& params);
  CgAccumulator(const CgParams& params, const ProfileGrid& grid);

  // Whether a frame at time t should be sampled: it lies in a window that is still open and t has
  // reached the next sample time k * sample_interval (the first: the first such time in a window)
  // after the last sample (within the tolerance). The DEM loop asks this before
  // building a Frame; offline, stored frames coarser than sample_interval are all taken once a
  // window has reached its first lattice time (a frame before it is not).
  bool wants(double t) const;

  // Take one sample (no interval check; frames outside every window are ignored). Windows that
  // end before t are finalised.
  void add(const Frame& frame);

  // Finalise every window (idempotent) and return all of them, one per make_windows() entry.
  const std::vector<CgWindowResult>& results();

  // Checkpoint: the running sums (block sums and counts of every window, the grid, the sampling
  // clock) into / from an HDF5 group. A restored accumulator continues exactly where the saved one
  // stopped; restore() throws IoError if the group was written for other windows or blocks.
  void save(const h5::Group& g) const;
  void restore(const h5::Group& g);

  const std::vector<TimeWindow>& windows() const { return windows_; }
  const std::optional<ProfileGrid>& grid() const { return grid_; }
  long samples_taken() const { return samples_taken_; }

 private:
  // Block sums of moments, kept for the whole run (a few hundred kB per window) so that a
  // checkpoint can be written at any time and finalised windows restored exactly.
  struct Sums {
    std::vector<Moments> block_sum;
    std::vector<long> block_count;
  };
  bool in_window(double t, const TimeWindow& w) const;
  void finalise(std::size_t n);

  CgParams params_;
  std::optional<ProfileGrid> grid_;
  std::vector<TimeWindow> windows_;
  std::vector<std::optional<Sums>> sums_;
  std::vector<char> done_;
  std::vector<CgWindowResult> results_;
  Moments sample_;
  MomentWorkspace work_;
  double tol_;
  double next_due_;
  long samples_taken_ = 0;
};

}  // namespace sift::cg
