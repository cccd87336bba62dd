#include "sift/continuum/error_norms.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sift::continuum {

ErrorNorms error_norms(std::span<const double> phi, std::span<const double> phi_exact) {
  if (phi.size() != phi_exact.size() || phi.empty())
    throw std::invalid_argument("error_norms: solutions must have the same, non-zero size");
  ErrorNorms e;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    const double d = std::abs(phi[i] - phi_exact[i]);
    e.l1 += d;
    // A NaN difference wins and stays (std::max would drop it).
    if (!std::isnan(e.linf) && !(d <= e.linf)) e.linf = d;
  }
  e.l1 /= static_cast<double>(phi.size());
  return e;
}

double mass_error(std::span<const double> phi, std::span<const double> phi_initial) {
  if (phi.size() != phi_initial.size() || phi.empty())
    throw std::invalid_argument("mass_error: solutions must have the same, non-zero size");
  // Pairwise differences first: the sums of two nearly equal profiles lose less that way.
  double difference = 0.0, mass0 = 0.0;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    difference += phi[i] - phi_initial[i];
    mass0 += phi_initial[i];
  }
  return mass0 > 0.0 ? std::abs(difference) / mass0 : std::abs(difference) / phi.size();
}

}  // namespace sift::continuum
