// Checkpointing of CgAccumulator: the running sums, so that a resumed run averages exactly the
// samples an uninterrupted one would have.
//
// Layout of the group (all in the run's scaled units):
//   attributes  version (1), windows, blocks, channels, has_grid, k_begin, nz, dz, stride,
//               next_due, samples_taken
//   windows     (nw x 2) window bounds, checked on restore
//   done        (nw) 1 where the window was finalised
//   counts      (nw x blocks) samples per block
//   sums/NNNNNN (blocks x channels*stride) block sums of moments, for windows with samples
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "sift/cg/accumulator.hpp"
#include "sift/error.hpp"

namespace sift::cg {

namespace {

std::string sums_name(std::size_t n) {
  std::string s = std::to_string(n);
  return std::string(6 - std::min<std::size_t>(6, s.size()), '0') + s;
}

}  // namespace

void CgAccumulator::save(const h5::Group& g) const {
  const auto nw = static_cast<std::uint64_t>(windows_.size());
  const auto nb = static_cast<std::uint64_t>(params_.blocks);
  g.set_attr("version", std::int64_t{1});
  g.set_attr("windows", static_cast<std::int64_t>(nw));
  g.set_attr("blocks", static_cast<std::int64_t>(nb));
  g.set_attr("channels", static_cast<std::int64_t>(Moments::linear_channels));
  g.set_attr("has_grid", static_cast<std::int64_t>(grid_.has_value()));
  if (grid_) {
    g.set_attr("k_begin", static_cast<std::int64_t>(grid_->k_begin));
    g.set_attr("nz", static_cast<std::int64_t>(grid_->nz));
    g.set_attr("dz", grid_->dz);
  }
  long stride = sample_.stride;  // the layout of the block sums (0 before the first sample)
  for (const auto& s : sums_)
    if (s) stride = s->block_sum.front().stride;
  g.set_attr("stride", static_cast<std::int64_t>(stride));
  g.set_attr("next_due", next_due_);
  g.set_attr("samples_taken", static_cast<std::int64_t>(samples_taken_));

  std::vector<double> bounds;
  std::vector<std::int64_t> done, counts;
  for (std::size_t n = 0; n < windows_.size(); ++n) {
    bounds.push_back(windows_[n].t0);
    bounds.push_back(windows_[n].t1);
    done.push_back(done_[n]);
    for (std::uint64_t b = 0; b < nb; ++b)
      counts.push_back(sums_[n] ? sums_[n]->block_count[b] : 0);
  }
  if (nw == 0) return;
  g.write("windows", std::span<const double>(bounds), h5::Dims{nw, 2});
  g.write("done", std::span<const std::int64_t>(done), h5::Dims{nw});
  g.write("counts", std::span<const std::int64_t>(counts), h5::Dims{nw, nb});
  const h5::Group sums = g.require_group("sums");
  for (std::size_t n = 0; n < windows_.size(); ++n) {
    if (!sums_[n]) continue;
    std::vector<double> flat;
    for (const Moments& m : sums_[n]->block_sum) flat.insert(flat.end(), m.data.begin(), m.data.end());
    const auto per_block = static_cast<std::uint64_t>(sums_[n]->block_sum.front().data.size());
    sums.write(sums_name(n), std::span<const double>(flat), h5::Dims{nb, per_block});
  }
}

void CgAccumulator::restore(const h5::Group& g) {
  auto fail = [&](const std::string& problem) {
    throw IoError(g.file_path(), g.path(), "cannot restore the coarse-graining state: " + problem);
  };
  if (g.attr_int64("version") != 1) fail("unknown version");
  const auto nw = static_cast<std::size_t>(g.attr_int64("windows"));
  const auto nb = static_cast<std::size_t>(g.attr_int64("blocks"));
  if (nw != windows_.size()) fail("it has " + std::to_string(nw) + " windows, the case " +
                                  std::to_string(windows_.size()));
  if (nb != static_cast<std::size_t>(params_.blocks)) fail("different cg.blocks");
  if (g.attr_int64("channels") != Moments::linear_channels) fail("different moment channels");

  grid_.reset();
  if (g.attr_int64("has_grid")) {
    ProfileGrid grid;
    grid.k_begin = static_cast<long>(g.attr_int64("k_begin"));
    grid.nz = static_cast<long>(g.attr_int64("nz"));
    grid.dz = g.attr_double("dz");
    grid_ = grid;
  }
  const long stride = static_cast<long>(g.attr_int64("stride"));
  next_due_ = g.attr_double("next_due");
  samples_taken_ = static_cast<long>(g.attr_int64("samples_taken"));
  for (auto& s : sums_) s.reset();
  std::fill(done_.begin(), done_.end(), 0);
  for (std::size_t n = 0; n < windows_.size(); ++n) {
    results_[n] = CgWindowResult{};
    results_[n].window = windows_[n];
  }
  if (nw == 0) return;

  const std::vector<double> bounds = g.read_double("windows");
  for (std::size_t n = 0; n < nw; ++n)
    if (bounds[2 * n] != windows_[n].t0 || bounds[2 * n + 1] != windows_[n].t1)
      fail("window " + std::to_string(n) + " differs");
  const std::vector<std::int64_t> done = g.read_int64("done");
  const std::vector<std::int64_t> counts = g.read_int64("counts");
  const h5::Group sums = g.open_group("sums");
  for (std::size_t n = 0; n < nw; ++n) {
    if (sums.exists(sums_name(n))) {
      if (!grid_ || stride < grid_->nz) fail("block sums without a grid");
      const std::vector<double> flat = sums.read_double(sums_name(n));
      Moments zero(*grid_, false, stride - grid_->nz);
      if (flat.size() != nb * zero.data.size()) fail("block sums of the wrong size");
      Sums s;
      s.block_sum.assign(nb, zero);
      s.block_count.assign(nb, 0);
      for (std::size_t b = 0; b < nb; ++b) {
        std::copy_n(flat.begin() + static_cast<std::ptrdiff_t>(b * zero.data.size()),
                    zero.data.size(), s.block_sum[b].data.begin());
        s.block_count[b] = counts[n * nb + b];
      }
      sums_[n] = std::move(s);
    }
    if (done[n]) finalise(n);
  }
}

}  // namespace sift::cg
