#pragma once
// The extent of a coordinate over many particles, for the grids and the flow reference that a
// rebuild sizes from it. A running std::min over 7000 particles is a chain of dependent
// compares (about 12 us on the soft paper scene, per rebuild, on the one thread that runs it):
// eight independent lanes let the loop vectorise. min and max do not round, so the lanes give
// the running scan's result exactly (NaNs are skipped as std::min skips them, unless the first
// value is one).
#include <algorithm>
#include <cstddef>

namespace sift::dem {

struct HeightRange {
  double lo, hi;
};

// The least and greatest of z[0, n), n > 0.
inline HeightRange height_range(const double* z, std::size_t n) {
  constexpr int lanes = 8;
  double lo[lanes], hi[lanes];
  for (int l = 0; l < lanes; ++l) lo[l] = hi[l] = z[0];
  std::size_t k = 0;
  for (; k + lanes <= n; k += lanes)
    for (int l = 0; l < lanes; ++l) {
      lo[l] = std::min(lo[l], z[k + l]);
      hi[l] = std::max(hi[l], z[k + l]);
    }
  for (; k < n; ++k) lo[0] = std::min(lo[0], z[k]), hi[0] = std::max(hi[0], z[k]);
  HeightRange r{lo[0], hi[0]};
  for (int l = 1; l < lanes; ++l) r.lo = std::min(r.lo, lo[l]), r.hi = std::max(r.hi, hi[l]);
  return r;
}

// Whether every z[0, n) is finite: z * 0 is 0 for those and NaN otherwise, and a sum with a NaN
// in it stays NaN (in lanes, as above).
inline bool all_finite(const double* z, std::size_t n) {
  constexpr int lanes = 8;
  double s[lanes] = {};
  std::size_t k = 0;
  for (; k + lanes <= n; k += lanes)
    for (int l = 0; l < lanes; ++l) s[l] += z[k + l] * 0.0;
  for (; k < n; ++k) s[0] += z[k] * 0.0;
  double t = 0.0;
  for (int l = 0; l < lanes; ++l) t += s[l];
  return t == 0.0;
}

}  // namespace sift::dem
