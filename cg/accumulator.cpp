#include "sift/cg/accumulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "sift/error.hpp"

namespace sift::cg {

std::vector<TimeWindow> make_windows(const CgParams& p) {
  std::vector<TimeWindow> out;
  const auto& w = p.windows;
  if (w.length > 0.0 && w.stop >= w.start) {
    // Counted, not stepped, so that t = start + n length carries no accumulated round-off.
    const long n = static_cast<long>(std::floor((w.stop - w.start) / w.length + 1e-9));
    for (long k = 0; k <= n; ++k) {
      const double t = w.start + static_cast<double>(k) * w.length;
      out.push_back({t, t + w.length, false});
    }
  }
  if (p.steady_t1 > p.steady_t0) out.push_back({p.steady_t0, p.steady_t1, true});
  return out;
}

namespace {

void check_params(const CgParams& p) {
  if (!(p.sample_interval > 0.0))
    throw ConfigError("", 0, "cg.sample_interval", std::to_string(p.sample_interval),
                      "must be positive", "sample_interval > 0");
  if (p.blocks < 1)
    throw ConfigError("", 0, "cg.blocks", std::to_string(p.blocks), "must be at least 1",
                      "blocks >= 1 (2 or more for standard errors)");
}

}  // namespace

CgAccumulator::CgAccumulator(const CgParams& params)
    : params_(params),
      windows_(make_windows(params)),
      sums_(windows_.size()),
      done_(windows_.size(), 0),
      results_(windows_.size()),
      tol_(1e-6 * params.sample_interval),
      next_due_(-std::numeric_limits<double>::infinity()) {
  check_params(params);
  // The first sample is the first lattice time k * sample_interval in a window: a window that
  // starts between two lattice times does not get an extra sample at its start (which LAMMPS's
  // dumps, every N steps on the same lattice, would not have).
  for (const TimeWindow& w : windows_) {
    const double first = std::ceil(w.t0 / params.sample_interval - 1e-6) * params.sample_interval;
    next_due_ = std::isinf(next_due_) ? first : std::min(next_due_, first);
  }
  if (params.z_min < params.z_max) grid_ = make_grid(params, Frame{});
  for (std::size_t n = 0; n < windows_.size(); ++n) results_[n].window = windows_[n];
}

CgAccumulator::CgAccumulator(const CgParams& params, const ProfileGrid& grid)
    : CgAccumulator(params) {
  grid_ = grid;
}

bool CgAccumulator::in_window(double t, const TimeWindow& w) const {
  return t >= w.t0 - tol_ && t <= w.t1 + tol_;
}

bool CgAccumulator::wants(double t) const {
  if (t < next_due_ - tol_) return false;
  for (std::size_t n = 0; n < windows_.size(); ++n)
    if (!done_[n] && in_window(t, windows_[n])) return true;
  return false;
}

void CgAccumulator::add(const Frame& frame) {
  const double t = frame.t;
  for (std::size_t n = 0; n < windows_.size(); ++n)
    if (!done_[n] && t > windows_[n].t1 + tol_) finalise(n);

  bool any = false;
  for (std::size_t n = 0; n < windows_.size(); ++n) any = any || (!done_[n] && in_window(t, windows_[n]));
  if (!any) return;

  if (!grid_) grid_ = make_grid(params_, frame);
  sample_moments(frame, params_, *grid_, sample_, work_, false);
  // Next due on the lattice k * sample_interval, so that a time step that does not divide the
  // interval does not make the samples drift.
  next_due_ = (std::floor(t / params_.sample_interval + 1e-6) + 1.0) * params_.sample_interval;
  ++samples_taken_;

  const int nb = params_.blocks;
  for (std::size_t n = 0; n < windows_.size(); ++n) {
    const TimeWindow& w = windows_[n];
    if (done_[n] || !in_window(t, w)) continue;
    if (!sums_[n]) {
      sums_[n].emplace();
      Moments zero = sample_;  // same layout (padding) as the samples
      zero.set_zero();
      sums_[n]->block_sum.assign(static_cast<std::size_t>(nb), zero);
      sums_[n]->block_count.assign(static_cast<std::size_t>(nb), 0);
    }
    const double x = (t - w.t0) / (w.t1 - w.t0) * nb;
    const int b = std::clamp(static_cast<int>(std::floor(x)), 0, nb - 1);
    sums_[n]->block_sum[static_cast<std::size_t>(b)].add(sample_);
    ++sums_[n]->block_count[static_cast<std::size_t>(b)];
  }
}

void CgAccumulator::finalise(std::size_t n) {
  done_[n] = 1;
  CgWindowResult& r = results_[n];
  r.window = windows_[n];
  if (!sums_[n]) return;  // no sample: filled in by results() once the grid is known
  const Sums& o = *sums_[n];
  Moments total = o.block_sum.front();
  total.set_zero();
  std::vector<CgFields> block_fields;
  long samples = 0;
  for (std::size_t b = 0; b < o.block_sum.size(); ++b) {
    if (o.block_count[b] == 0) continue;
    samples += o.block_count[b];
    total.add(o.block_sum[b]);
    Moments mean = o.block_sum[b];
    mean.scale(1.0 / static_cast<double>(o.block_count[b]));
    block_fields.push_back(derive_fields(mean));
  }
  total.scale(1.0 / static_cast<double>(samples));
  r.samples = samples;
  r.blocks_used = static_cast<int>(block_fields.size());
  r.mean = derive_fields(total);

  // se: walk the fields of the se object and of every block in the same order.
  r.se = r.mean;
  const std::size_t nb = block_fields.size();
  std::vector<std::vector<std::vector<double>*>> block_views(nb);
  for (std::size_t b = 0; b < nb; ++b)
    for_each_field_mut(block_fields[b], [&](std::vector<double>& v) { block_views[b].push_back(&v); });
  std::size_t field = 0;
  for_each_field_mut(r.se, [&](std::vector<double>& se) {
    for (std::size_t q = 0; q < se.size(); ++q) {
      if (nb < 2) {
        se[q] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      double mean = 0.0;
      for (std::size_t b = 0; b < nb; ++b) mean += (*block_views[b][field])[q];
      mean /= static_cast<double>(nb);
      double ss = 0.0;
      for (std::size_t b = 0; b < nb; ++b) {
        const double d = (*block_views[b][field])[q] - mean;
        ss += d * d;
      }
      se[q] = std::sqrt(ss / (static_cast<double>(nb) * static_cast<double>(nb - 1)));
    }
    ++field;
  });
  r.blocks = std::move(block_fields);
}

const std::vector<CgWindowResult>& CgAccumulator::results() {
  for (std::size_t n = 0; n < windows_.size(); ++n)
    if (!done_[n]) finalise(n);
  // Windows without samples: zero means and NaN errors on the grid, so every window has a row.
  for (CgWindowResult& r : results_) {
    if (r.samples > 0 || !grid_ || r.mean.nz() == static_cast<std::size_t>(grid_->nz)) continue;
    r.mean = derive_fields(Moments(*grid_, false));
    r.se = r.mean;
    for_each_field_mut(r.se, [](std::vector<double>& v) {
      std::fill(v.begin(), v.end(), std::numeric_limits<double>::quiet_NaN());
    });
  }
  return results_;
}

}  // namespace sift::cg
