#include "sift/continuum/profile_tools.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sift::continuum {

void validate_profile(const Profile& p, std::string_view what) {
  const std::string name(what);
  if (p.z.empty() || p.z.size() != p.value.size())
    throw std::invalid_argument(name + ": z and value must be non-empty and of equal length");
  for (std::size_t k = 0; k < p.z.size(); ++k) {
    if (!std::isfinite(p.z[k]) || !std::isfinite(p.value[k]))
      throw std::invalid_argument(name + ": non-finite entry");
    if (k > 0 && p.z[k] < p.z[k - 1]) throw std::invalid_argument(name + ": z must be ascending");
  }
}

double evaluate(const Profile& p, double z) {
  const auto& zs = p.z;
  if (z <= zs.front()) return p.value.front();
  if (z >= zs.back()) return p.value.back();
  const auto k = static_cast<std::size_t>(std::upper_bound(zs.begin(), zs.end(), z) - zs.begin());
  const double z0 = zs[k - 1], z1 = zs[k];  // z0 <= z < z1, so z1 > z0
  const double s = (z - z0) / (z1 - z0);
  return p.value[k - 1] + s * (p.value[k] - p.value[k - 1]);
}

double max_on(const Profile& p, double a, double b) {
  // Linear between points: the largest value is at an end or at a point (either side of a jump).
  double m = std::max(evaluate(p, a), evaluate(p, b));
  for (std::size_t k = 0; k < p.z.size(); ++k)
    if (p.z[k] > a && p.z[k] < b) m = std::max(m, p.value[k]);
  return m;
}

double average(const Profile& p, double a, double b) {
  // Between consecutive profile points the interpolant is linear (a jump, i.e. a repeated z,
  // sits at a point), so the midpoint rule on each sub-interval is exact.
  double integral = 0.0;
  double left = a;
  const auto first = std::upper_bound(p.z.begin(), p.z.end(), a);
  for (auto it = first; it != p.z.end() && *it < b; ++it) {
    if (*it > left) {
      integral += evaluate(p, 0.5 * (left + *it)) * (*it - left);
      left = *it;
    }
  }
  integral += evaluate(p, 0.5 * (left + b)) * (b - left);
  return integral / (b - a);
}

std::vector<double> cell_averages(const Profile& p, const Grid& grid) {
  std::vector<double> out(grid.cells);
  for (int i = 0; i < grid.cells; ++i) out[i] = average(p, grid.face(i), grid.face(i + 1));
  return out;
}

}  // namespace sift::continuum
