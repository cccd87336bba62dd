#pragma once
// Initial cell averages of phi^l for the kinds of [pde.initial] (DESIGN §6):
//   uniform  phi^l = phi_large everywhere;
//   inverse  small on top of large: phi^l = 1 for z < phi_large h, 0 above;
//   normal   large on top of small (already segregated): phi^l = 1 for z > (1 - phi_large) h;
//   profile  the given phi^l(z), linearly interpolated.
// Averages are exact (the cell holding an interface gets its covered fraction), so the discrete
// mass equals the continuous one and mass errors measure the scheme, not the initial data.
#include <vector>

#include "sift/continuum/grid.hpp"
#include "sift/continuum/pde_params.hpp"

namespace sift::continuum {

// Throws std::invalid_argument when phi_large or a profile value lies outside [0, 1].
std::vector<double> initial_cell_averages(const InitialCondition& initial, const Grid& grid);

}  // namespace sift::continuum
