#pragma once
// Measures of depth-normalised phi_l profiles (values on equal cells of [0, h], bottom first) and
// of their history, shared by the DEM side and the PDE side of the comparison.
#include <span>
#include <vector>

#include "sift/coupling/case/case.hpp"

namespace sift::coupling {

// Profiles are compared on this many cells of [0, h] (and the seeded PDE solved on as many,
// unless the case gives pde.cells).
inline constexpr int compare_cells = run_comparison_cells;
// Segregation is "90%" when the index S reaches this fraction of its steady value.
inline constexpr double segregated_fraction = 0.9;

// Arithmetic mean; NaN for no values.
double mean_of(std::span<const double> v);

// Segregation index S = 2 (com_l - com_s) / h: 0 when mixed, 1 when a pure large layer lies on a
// pure small one (and 0 for a profile with one species only).
double segregation_index(std::span<const double> phi);

// Height of the large particles' centre of mass in a flow of depth h (NaN without large ones).
double centre_of_mass(std::span<const double> phi, double h);

// First time S reaches segregated_fraction of `reference`, linearly interpolated between the
// samples; NaN if it never does.
double time_to_90(const std::vector<double>& t, const std::vector<double>& S, double reference);

}  // namespace sift::coupling
