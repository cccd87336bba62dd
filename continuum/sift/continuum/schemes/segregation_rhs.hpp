#pragma once
// The method-of-lines right-hand side of the segregation-diffusion equation (DESIGN §5),
//   d phi_i/dt = -(G_{i+1/2} - G_{i-1/2}) / dz,   G = F(phi_L, phi_R) - D (phi_{i+1} - phi_i)/dz,
// on the cell averages phi_i of phi = phi^l. G is zero at both walls exactly, so sum_i phi_i dz is
// conserved to round-off. F is the Godunov flux of q phi (1 - phi) (q evaluated at the face) on
// face values from the chosen reconstruction; diffusion is the central two-point flux with D at
// the face. The class knows nothing of SUNDIALS: integrators call it through thin adapters.
//
// Not thread-safe: a call uses internal scratch storage for the face fluxes.
#include <span>
#include <vector>

#include "sift/continuum/grid.hpp"
#include "sift/continuum/pde_params.hpp"

namespace sift::continuum {

class SegregationRhs {
 public:
  // Reads q, D (or their profiles), h, cells, scheme and limiter; throws std::invalid_argument
  // for cells < 2, h <= 0, D < 0 or a malformed profile.
  explicit SegregationRhs(const PdeParams& params);

  const Grid& grid() const { return grid_; }
  int cells() const { return grid_.cells; }
  // Half-bandwidth of d(rhs)/d(phi): 2 for the reconstructed fluxes, 1 for first order and
  // central, 3 for central4 (its one-sided faces next to the walls reach three cells away).
  int bandwidth() const {
    if (scheme_ == Scheme::central4) return 3;
    return scheme_ == Scheme::godunov_first_order || scheme_ == Scheme::central ? 1 : 2;
  }
  // The face derivatives of face_flux_jacobian: per face, the cells j - stencil_offset ..
  // j - stencil_offset + stencil_width - 1.
  static constexpr int stencil_width = 6, stencil_offset = 3;

  // Full right-hand side: segregation plus diffusion.
  void operator()(std::span<const double> phi, std::span<double> dphi_dt) const;
  // The two parts separately, for IMEX splitting (explicit segregation, implicit diffusion).
  void segregation(std::span<const double> phi, std::span<double> dphi_dt) const;
  void diffusion(std::span<const double> phi, std::span<double> dphi_dt) const;

  // Diffusion is linear: d(diffusion)_i/d(phi_j) for j = i-1, i, i+1 (tridiagonal; the first
  // lower and last upper entries are zero).
  double diffusion_lower(int i) const { return i > 0 ? D_face_[i] * inv_dz2_ : 0.0; }
  double diffusion_upper(int i) const { return i + 1 < cells() ? D_face_[i + 1] * inv_dz2_ : 0.0; }
  double diffusion_diagonal(int i) const { return -(D_face_[i] + D_face_[i + 1]) * inv_dz2_; }

  // Derivatives of the total flux G_j at each interior face j with respect to the cells
  // j-3 .. j+2 around it: dG[6 j + m] = dG_j / dphi_{j-3+m} (zero for cells outside the grid
  // or the scheme's stencil; the mirrored wall values are folded into the wall cell). The
  // segregation part is a one-sided difference quotient with increment 1e-8 (phi is O(1) by
  // construction), the diffusion part exact; for central4 both are exact (G is F of a linear
  // combination of the cells plus a linear term). Assembling J(i,k) from these face derivatives makes every column sum
  // of the Jacobian vanish to round-off, which is what keeps Newton corrections conservative.
  void face_flux_jacobian(std::span<const double> phi, std::vector<double>& dG) const;

  double max_abs_q() const { return max_abs_q_; }
  double max_D() const { return max_D_; }
  double min_D() const { return min_D_; }  // over interior faces
  bool has_diffusion() const { return max_D_ > 0.0; }
  // max|q| dz / min D: the cell Peclet number (infinite when D vanishes somewhere).
  double cell_peclet() const;

  const std::vector<double>& q_face() const { return q_face_; }
  const std::vector<double>& D_face() const { return D_face_; }

 private:
  template <class FaceValue>
  void segregation_fluxes(std::span<const double> phi, FaceValue face_value) const;
  void compute_segregation_fluxes(std::span<const double> phi) const;
  // Segregation flux at interior face j from the stencil values (phi_{j-2}, .., phi_{j+1}).
  double segregation_face_flux(int j, const double* stencil) const;
  // central4 at interior face j: the first cell of its four-cell stencil, and the weights that
  // give the face's point value and its derivative times dz from those cells' averages.
  struct Central4Stencil {
    int first;
    const double* value;
    const double* slope;
  };
  Central4Stencil central4_stencil(int j) const;
  struct Central4Face {
    double value, slope;  // the point value and dz times the derivative at the face
  };
  static Central4Face central4_face(const Central4Stencil& s, std::span<const double> phi);
  // Into flux_: the segregation flux at each face, minus the diffusive flux if asked.
  void central4_fluxes(std::span<const double> phi, bool with_diffusion) const;

  Grid grid_;
  Scheme scheme_;
  Limiter limiter_;
  std::vector<double> q_face_;  // q at faces 0..cells (walls unused: flux is zero there)
  std::vector<double> D_face_;  // D at faces, zero at the walls
  double inv_dz_, inv_dz2_;
  double max_abs_q_ = 0.0, max_D_ = 0.0, min_D_ = 0.0;
  mutable std::vector<double> flux_;  // segregation flux at faces 0..cells
};

}  // namespace sift::continuum
