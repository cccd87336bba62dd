#include "sift/cg/profile_grid.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "sift/cg/kernels/kernel.hpp"
#include "sift/error.hpp"

namespace sift::cg {

std::vector<double> ProfileGrid::nodes() const {
  std::vector<double> out(static_cast<std::size_t>(nz));
  for (long k = 0; k < nz; ++k) out[static_cast<std::size_t>(k)] = z(k);
  return out;
}

long ProfileGrid::first_at_or_above(double zq) const {
  long k = static_cast<long>(std::ceil(zq / dz)) - k_begin;
  k = std::clamp(k, 0L, nz);
  while (k > 0 && z(k - 1) >= zq) --k;
  while (k < nz && z(k) < zq) ++k;
  return k;
}

long ProfileGrid::first_above(double zq) const {
  long k = static_cast<long>(std::floor(zq / dz)) - k_begin;
  k = std::clamp(k, 0L, nz);
  while (k > 0 && z(k - 1) > zq) --k;
  while (k < nz && z(k) <= zq) ++k;
  return k;
}

ProfileGrid ProfileGrid::covering(double z_lo, double z_hi, double dz) {
  ProfileGrid g;
  g.dz = dz;
  g.k_begin = static_cast<long>(std::floor(z_lo / dz));
  const long k_end = static_cast<long>(std::ceil(z_hi / dz));
  g.nz = std::max(k_end - g.k_begin + 1, 1L);
  return g;
}

ProfileGrid make_grid(const CgParams& p, const Frame& frame) {
  if (!(p.dz > 0.0))
    throw ConfigError("", 0, "cg.dz", std::to_string(p.dz), "profile spacing must be positive",
                      "dz > 0");
  if (!(p.width > 0.0))
    throw ConfigError("", 0, "cg.width", std::to_string(p.width), "kernel width must be positive",
                      "width > 0");
  if (p.z_min < p.z_max) return ProfileGrid::covering(p.z_min, p.z_max, p.dz);
  const double c = kernel_cutoff(p.kernel, p.width);
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const auto& r : frame.position) {
    lo = std::min(lo, r.z());
    hi = std::max(hi, r.z());
  }
  if (frame.position.empty()) lo = hi = 0.0;
  return ProfileGrid::covering(lo - c, hi + c, p.dz);
}

}  // namespace sift::cg
