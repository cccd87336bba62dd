#pragma once
// The PDE of a case seeded from the DEM (analysis steps 3 and 4): the case's [pde] numerics with
// q, D, the flow's depth h and the DEM's phi_l profile at t_e as the initial state, output at the
// DEM windows' times (counted from t_e).
#include <vector>

#include "sift/continuum/solve.hpp"
#include "sift/coupling/case/case.hpp"

namespace sift::coupling {

// phi0: profile on equal cells of [0, h]; times: output times after the start (the last is t_end).
continuum::PdeParams seeded_pde(const Case& c, double q, double D, double h,
                                const std::vector<double>& phi0, const std::vector<double>& times);

// Solution rows 1.. (row 0 is the initial state) resampled on `cells` centres of [0, 1]
// (GSL's linear interpolation between cell centres, constant beyond the outer ones), one row
// after another.
std::vector<double> pde_rows(const continuum::PdeSolution& s, int cells);
// Row k alone, resampled the same way.
std::vector<double> pde_row(const continuum::PdeSolution& s, int k, int cells);

}  // namespace sift::coupling
