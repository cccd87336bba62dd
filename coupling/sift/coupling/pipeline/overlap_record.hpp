#pragma once
// How soft the contacts were: the largest overlap (relative to the smaller diameter of each
// pair) in each interval of cg.windows.length from t = 0, and the settling phase before t = 0.
// Written to /dem (datasets max_overlap, max_overlap_t0, window_max_overlap; attributes
// max_overlap, steady_max_overlap, settle_*) and printed in the summary.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "sift/coupling/case/case.hpp"
#include "sift/cg/accumulator.hpp"
#include "sift/dem/engine.hpp"
#include "sift/h5/h5.hpp"

namespace sift::coupling {

struct OverlapRecord {
  double interval = 1.0;       // scaled time
  std::vector<double> peak;    // peak[k]: largest overlap in [k interval, (k + 1) interval)
  std::optional<dem::SettleResult> settle;

  std::size_t bin(double t) const {
    const double k = std::floor(t / interval);
    if (!(k > 0)) return 0;
    return std::min(static_cast<std::size_t>(k), peak.empty() ? 0 : peak.size() - 1);
  }
  // The largest overlap of the intervals that meet [t0, t1].
  double over(double t0, double t1) const;
};

void write_settle_attributes(const h5::Group& root, const Case& c, const dem::SettleResult& s);
void write_overlap_record(const h5::Group& root, const Case& c, const OverlapRecord& r,
                          const std::vector<cg::CgWindowResult>& windows);
// Markdown lines for the run summary.
std::string overlap_summary(const Case& c, const OverlapRecord& r,
                            const std::vector<cg::CgWindowResult>& windows);

}  // namespace sift::coupling
