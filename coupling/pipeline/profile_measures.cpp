#include "sift/coupling/pipeline/profile_measures.hpp"

#include <limits>
#include <numeric>

namespace sift::coupling {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
}  // namespace

double mean_of(std::span<const double> v) {
  return v.empty() ? nan : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double segregation_index(std::span<const double> phi) {
  const double n = static_cast<double>(phi.size());
  double ml = 0, ms = 0, zl = 0, zs = 0;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    const double z = (static_cast<double>(i) + 0.5) / n;
    ml += phi[i];
    ms += 1 - phi[i];
    zl += z * phi[i];
    zs += z * (1 - phi[i]);
  }
  if (ml <= 0 || ms <= 0) return 0;
  return 2 * (zl / ml - zs / ms);
}

double centre_of_mass(std::span<const double> phi, double h) {
  const double n = static_cast<double>(phi.size());
  double m = 0, zm = 0;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    m += phi[i];
    zm += (static_cast<double>(i) + 0.5) / n * h * phi[i];
  }
  return m > 0 ? zm / m : nan;
}

double time_to_90(const std::vector<double>& t, const std::vector<double>& S, double reference) {
  const double level = segregated_fraction * reference;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (S[k] >= level) {
      if (k == 0) return t[0];
      const double s = (level - S[k - 1]) / (S[k] - S[k - 1]);
      return t[k - 1] + s * (t[k] - t[k - 1]);
    }
  }
  return nan;
}

}  // namespace sift::coupling
