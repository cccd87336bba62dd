#pragma once
// Writing a PDE solution as the /pde group of a run file (DESIGN §8), in the case's units.
#include <optional>

#include "sift/continuum/solve.hpp"
#include "sift/coupling/case/case.hpp"
#include "sift/h5/h5.hpp"

namespace sift::coupling {

// `params` are the scaled parameters the solution was computed with; units converts t, z, q, D
// and h back to the case's units. errors, when present, fill /pde/exact and /pde/error.
void write_pde_group(const h5::Group& root, const continuum::PdeParams& params, const Units& units,
                     const continuum::PdeSolution& solution,
                     const std::optional<continuum::PdeErrors>& errors);

}  // namespace sift::coupling
