#include "sift/dem/neighbor/flow_reference.hpp"

#include "sift/dem/neighbor/height_range.hpp"

#include "sift/dem/particles.hpp"

#include <algorithm>
#include <cmath>

namespace sift::dem {

FlowReference FlowReference::measure(const Particles& p, double bin, long long step) {
  FlowReference r;
  r.bound.step = step;
  const int nf = p.n_flow;
  if (nf == 0) return r;
  if (!all_finite(p.z.data(), nf)) return r;  // V = 0; the state check names the particle
  const HeightRange range = height_range(p.z.data(), nf);
  const double z_min = range.lo, z_max = range.hi;
  // A particle flung far above the flow must not make the bins unbounded: at most max_bins.
  bin = std::max(bin, (z_max - z_min) / max_bins);
  const int nb = static_cast<int>((z_max - z_min) / bin) + 1;
  std::vector<double> sx(nb, 0.0), sy(nb, 0.0), sz(nb, 0.0);
  std::vector<int> count(nb, 0);
  for (int i = 0; i < nf; ++i) {
    const int b = std::min(nb - 1, static_cast<int>((p.z[i] - z_min) / bin));
    sx[b] += p.vx[i], sy[b] += p.vy[i], sz[b] += p.z[i];
    ++count[b];
  }
  for (int b = 0; b < nb; ++b) {
    if (count[b] < min_count) continue;
    r.z.push_back(sz[b] / count[b]);  // the bin's mean height: nodes strictly ascending
    r.vx.push_back(sx[b] / count[b]);
    r.vy.push_back(sy[b] / count[b]);
  }
  for (std::size_t k = 0; k < r.z.size(); ++k)
    if (!std::isfinite(r.vx[k]) || !std::isfinite(r.vy[k])) {
      r.z.clear(), r.vx.clear(), r.vy.clear();
      break;
    }
  return r;
}

void FlowReference::at(double zq, double& ux, double& uy) const {
  const std::size_t n = z.size();
  if (n == 0) {
    ux = uy = 0.0;
    return;
  }
  if (zq <= z.front()) {
    ux = vx.front(), uy = vy.front();
    return;
  }
  if (zq >= z.back()) {
    ux = vx.back(), uy = vy.back();
    return;
  }
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(z.begin(), z.end(), zq) - z.begin());
  const double f = (zq - z[k - 1]) / (z[k] - z[k - 1]);
  ux = vx[k - 1] + f * (vx[k] - vx[k - 1]);
  uy = vy[k - 1] + f * (vy[k] - vy[k - 1]);
}

void FlowReference::finish(const Particles& p) {
  double& slope = bound.slope;
  double& max_vx = bound.max_vx;
  double& max_vy = bound.max_vy;
  double& base_speed = bound.base_speed;
  slope = max_vx = max_vy = base_speed = 0.0;
  for (std::size_t k = 0; k < z.size(); ++k) {
    max_vx = std::max(max_vx, std::abs(vx[k]));
    max_vy = std::max(max_vy, std::abs(vy[k]));
    if (k > 0)
      slope = std::max(slope, std::hypot(vx[k] - vx[k - 1], vy[k] - vy[k - 1]) / (z[k] - z[k - 1]));
  }
  for (std::size_t j = p.n_flow; j < p.size(); ++j) {
    double ux, uy;
    at(p.z[j], ux, uy);
    base_speed = std::max(base_speed, std::hypot(ux, uy));
  }
}

}  // namespace sift::dem
