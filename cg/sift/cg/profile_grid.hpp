#pragma once
// The coordinate choice of the chute: fields are z-profiles, averaged over the periodic area A.
// A 3D kernel integrated over x and y is then the 1D kernel l(z - z_i) divided by A, which is all
// the kernels/ have to provide.
//
// Nodes sit on the lattice z_k = (k_begin + k) dz, k = 0..nz-1, so two grids with commensurate
// spacings share nodes bit for bit, and a field at a node does not depend on the grid around it
// (every field is evaluated pointwise, nothing is binned).
#include <cmath>
#include <vector>

#include "sift/cg/frame.hpp"
#include "sift/cg/cg_params.hpp"

namespace sift::cg {

struct ProfileGrid {
  long k_begin = 0;
  long nz = 0;
  double dz = 0.1;

  double z(long k) const { return static_cast<double>(k_begin + k) * dz; }
  std::vector<double> nodes() const;

  // First node index with z_k >= z (nz if none); nodes are never counted from a rounded division
  // alone: the result is corrected against z(k) itself so that "z_k >= z" holds exactly.
  long first_at_or_above(double z) const;
  // First node index with z_k > z.
  long first_above(double z) const;

  // Nodes covering [z_lo, z_hi] (outward to the lattice).
  static ProfileGrid covering(double z_lo, double z_hi, double dz);
};

// The grid a run uses: [CgParams::z_min, z_max] when both are set, else the frame's particles
// (base included) from min z - cutoff to max z + cutoff, so that the extended stress below the base
// and the decay above the free surface are both on the grid. Checks dz > 0 and width > 0.
ProfileGrid make_grid(const CgParams& params, const Frame& frame);

}  // namespace sift::cg
