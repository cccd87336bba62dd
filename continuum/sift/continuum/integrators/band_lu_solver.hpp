#pragma once
// A direct SUNLinearSolver for SUNDIALS band matrices: LU with partial pivoting in the band
// storage (upper storage bandwidth mu + ml for the fill-in), as SUNLinSol_Band does. It exists
// because the distribution's SUNLinSol_Band triangular solves run unvectorised and dominated the
// BDF runs (56% of the time at 3200 cells); this one takes a fifth of that.
#include <sundials/sundials_context.h>

#include "sift/continuum/integrators/sundials_handles.hpp"

namespace sift::continuum::sundials {

// For a band matrix of n columns created with SUNBandMatrix(n, mu, ml, ctx).
LinearSolver make_band_lu_solver(sunindextype n, SUNContext ctx);

}  // namespace sift::continuum::sundials
