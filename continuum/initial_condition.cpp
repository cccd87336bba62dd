#include "sift/continuum/initial_condition.hpp"

#include <algorithm>
#include <stdexcept>

#include "sift/continuum/profile_tools.hpp"

namespace sift::continuum {

namespace {

// Average over each cell of the indicator of [lo, hi].
std::vector<double> indicator_averages(double lo, double hi, const Grid& grid) {
  std::vector<double> out(grid.cells);
  for (int i = 0; i < grid.cells; ++i) {
    const double a = grid.face(i), b = grid.face(i + 1);
    out[i] = std::max(0.0, std::min(b, hi) - std::max(a, lo)) / (b - a);
  }
  return out;
}

}  // namespace

std::vector<double> initial_cell_averages(const InitialCondition& initial, const Grid& grid) {
  const double phi0 = initial.phi_large;
  if (initial.kind != InitialKind::profile && !(phi0 >= 0.0 && phi0 <= 1.0))
    throw std::invalid_argument("pde.initial.phi_large must lie in [0, 1]");
  switch (initial.kind) {
    case InitialKind::uniform: return std::vector<double>(grid.cells, phi0);
    case InitialKind::inverse: return indicator_averages(0.0, phi0 * grid.h, grid);
    case InitialKind::normal: return indicator_averages((1.0 - phi0) * grid.h, grid.h, grid);
    case InitialKind::profile: {
      validate_profile(initial.profile, "pde.initial.profile");
      for (double v : initial.profile.value)
        if (!(v >= 0.0 && v <= 1.0))
          throw std::invalid_argument("pde.initial.profile: phi_large values must lie in [0, 1]");
      return cell_averages(initial.profile, grid);
    }
  }
  throw std::invalid_argument("pde.initial.kind: unknown kind");
}

}  // namespace sift::continuum
