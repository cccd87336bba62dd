#pragma once
// `sift pde`'s work: only the [pde] part of a case, solved into a run file's /pde, with the
// errors against an exact solution where the case has one (continuum/exact_solutions).
#include <optional>
#include <string>

#include "sift/continuum/exact/exact_solution.hpp"
#include "sift/continuum/solve.hpp"
#include "sift/coupling/case/case.hpp"
#include "sift/coupling/workflows/output_options.hpp"

namespace sift::coupling {

struct PdeResult {
  std::string output;                             // the run file written
  continuum::PdeSolution solution;                // in scaled units
  std::optional<continuum::ExactSolution> exact;  // none: no exact solution for the case
  std::optional<continuum::PdeErrors> errors;     // against exact, per output time
};

PdeResult solve_pde_case(const Case& c, const OutputOptions& o);

}  // namespace sift::coupling
