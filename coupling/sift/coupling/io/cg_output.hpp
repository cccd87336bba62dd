#pragma once
// The /cg group (DESIGN §8): z (nz), t0 and t1 (nw), steady (nw: 1 for the steady window),
// samples (nw), and every field of cg::for_each_field as (nw x nz), (nw x nz x 3) or
// (nw x nz x 3 x 3) with its standard error NAME_se; attributes kernel, width, cutoff, split.
// Values are converted to the case's units.
#include <vector>

#include "sift/coupling/case/case.hpp"
#include "sift/cg/accumulator.hpp"
#include "sift/h5/h5.hpp"

namespace sift::coupling {

void write_cg_group(const h5::Group& root, const cg::CgParams& params, const Units& units,
                    const std::vector<cg::CgWindowResult>& windows);

// Unit scale of a /cg field by its name (rho..., velocity..., ...stress..., beta..., phi...).
double cg_field_scale(const std::string& name, const Units& units);

}  // namespace sift::coupling
