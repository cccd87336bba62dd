#include "sift/continuum/schemes/segregation_rhs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sift/continuum/profile_tools.hpp"
#include "sift/continuum/schemes/godunov_flux.hpp"
#include "sift/continuum/schemes/reconstruction.hpp"

namespace sift::continuum {

SegregationRhs::SegregationRhs(const PdeParams& params)
    : grid_(params.h, params.cells),
      scheme_(params.scheme),
      limiter_(params.limiter),
      q_face_(params.cells + 1),
      D_face_(params.cells + 1, 0.0),
      inv_dz_(1.0 / grid_.dz()),
      inv_dz2_(inv_dz_ * inv_dz_),
      flux_(params.cells + 1, 0.0) {
  if (!params.q_profile.empty()) validate_profile(params.q_profile, "pde q_profile");
  if (!params.D_profile.empty()) validate_profile(params.D_profile, "pde D_profile");
  if (!std::isfinite(params.q)) throw std::invalid_argument("pde: q must be finite");
  if (!(params.D >= 0.0) || !std::isfinite(params.D))
    throw std::invalid_argument("pde: diffusivity D must be finite and >= 0");
  if (scheme_ == Scheme::central4 && params.cells < 4)
    throw std::invalid_argument("pde: the central4 scheme needs at least 4 cells");
  min_D_ = std::numeric_limits<double>::infinity();
  for (int j = 0; j <= cells(); ++j) {
    const double z = grid_.face(j);
    q_face_[j] = params.q_profile.empty() ? params.q : evaluate(params.q_profile, z);
    max_abs_q_ = std::max(max_abs_q_, std::abs(q_face_[j]));
    if (j == 0 || j == cells()) continue;  // walls: no flux of either kind
    const double D = params.D_profile.empty() ? params.D : evaluate(params.D_profile, z);
    if (!(D >= 0.0)) throw std::invalid_argument("pde D_profile: D must be >= 0 everywhere");
    D_face_[j] = D;
    max_D_ = std::max(max_D_, D);
    min_D_ = std::min(min_D_, D);
  }
}

namespace {
// Fourth-order face values and derivatives (times dz) from four cell averages: the first and
// second derivatives of the quartic through the primitive's values at the five cell
// boundaries. Interior faces are centred on cells j-2 .. j+1; the face above the bottom wall
// cell uses cells 0..3, the one below the top wall cell n-4 .. n-1.
constexpr double c4_value_centred[4] = {-1.0 / 12, 7.0 / 12, 7.0 / 12, -1.0 / 12};
constexpr double c4_slope_centred[4] = {1.0 / 12, -15.0 / 12, 15.0 / 12, -1.0 / 12};
constexpr double c4_value_bottom[4] = {3.0 / 12, 13.0 / 12, -5.0 / 12, 1.0 / 12};
constexpr double c4_slope_bottom[4] = {-11.0 / 12, 9.0 / 12, 3.0 / 12, -1.0 / 12};
constexpr double c4_value_top[4] = {1.0 / 12, -5.0 / 12, 13.0 / 12, 3.0 / 12};
constexpr double c4_slope_top[4] = {1.0 / 12, -3.0 / 12, -9.0 / 12, 11.0 / 12};
}  // namespace

SegregationRhs::Central4Stencil SegregationRhs::central4_stencil(int j) const {
  if (j == 1) return {0, c4_value_bottom, c4_slope_bottom};
  if (j == cells() - 1) return {cells() - 4, c4_value_top, c4_slope_top};
  return {j - 2, c4_value_centred, c4_slope_centred};
}

SegregationRhs::Central4Face SegregationRhs::central4_face(const Central4Stencil& s,
                                                          std::span<const double> phi) {
  // Weighted differences from the first cell (the value weights sum to one, the slope weights
  // to zero): a uniform state has exactly its value and a zero slope, no round-off.
  const double base = phi[s.first];
  Central4Face f{base, 0.0};
  for (int m = 1; m < 4; ++m) {
    f.value += s.value[m] * (phi[s.first + m] - base);
    f.slope += s.slope[m] * (phi[s.first + m] - base);
  }
  return f;
}

void SegregationRhs::central4_fluxes(std::span<const double> phi, bool with_diffusion) const {
  const int n = cells();
  double* G = flux_.data();
  for (int j = 1; j < n; ++j) {
    const Central4Face f = central4_face(central4_stencil(j), phi);
    G[j] = q_face_[j] * f.value * (1.0 - f.value) -
           (with_diffusion ? D_face_[j] * f.slope * inv_dz_ : 0.0);
  }
  G[0] = G[n] = 0.0;
}

double SegregationRhs::cell_peclet() const {
  if (min_D_ <= 0.0) return std::numeric_limits<double>::infinity();
  return max_abs_q_ * grid_.dz() / min_D_;
}

template <class FaceValue>
void SegregationRhs::segregation_fluxes(std::span<const double> phi, FaceValue face_value) const {
  // Interior face j lies between cells j-1 (below) and j (above). Beyond a wall the cell value is
  // mirrored, which gives the wall cell a zero slope: the wall flux itself is never computed.
  const int n = cells();
  const double* p = phi.data();
  double* f = flux_.data();
  const double* q = q_face_.data();
  for (int j = 1; j < n; ++j) {
    const double below2 = p[std::max(j - 2, 0)];
    const double below = p[j - 1];
    const double above = p[j];
    const double above2 = p[std::min(j + 1, n - 1)];
    const double phi_L = face_value(below2, below, above);
    const double phi_R = face_value(above2, above, below);
    f[j] = godunov_flux(q[j], phi_L, phi_R);
  }
  f[0] = 0.0;
  f[n] = 0.0;
}

void SegregationRhs::compute_segregation_fluxes(std::span<const double> phi) const {
  switch (scheme_) {
    case Scheme::godunov_first_order:
      segregation_fluxes(phi, [](double, double c, double) { return c; });
      break;
    case Scheme::central:
      // Both face values are the mean, and the Godunov flux of equal states is F itself.
      segregation_fluxes(phi, [](double, double c, double p) { return 0.5 * (c + p); });
      break;
    case Scheme::central4: central4_fluxes(phi, false); break;
    case Scheme::godunov_weno3:
      segregation_fluxes(phi, [](double m, double c, double p) { return weno3_face(m, c, p); });
      break;
    case Scheme::godunov_muscl:
      switch (limiter_) {
        case Limiter::minmod: segregation_fluxes(phi, [](double m, double c, double p) {
            return muscl_face<Limiter::minmod>(m, c, p);
          }); break;
        case Limiter::van_leer: segregation_fluxes(phi, [](double m, double c, double p) {
            return muscl_face<Limiter::van_leer>(m, c, p);
          }); break;
        case Limiter::mc: segregation_fluxes(phi, [](double m, double c, double p) {
            return muscl_face<Limiter::mc>(m, c, p);
          }); break;
      }
      break;
  }
}

double SegregationRhs::segregation_face_flux(int j, const double* v) const {
  // v = (phi_{j-2}, phi_{j-1}, phi_j, phi_{j+1}) with wall mirroring already applied.
  double phi_L = v[1], phi_R = v[2];
  switch (scheme_) {
    case Scheme::godunov_first_order: break;
    case Scheme::central: phi_L = phi_R = 0.5 * (v[1] + v[2]); break;
    case Scheme::central4: break;  // face_flux_jacobian differentiates it on its own stencil
    case Scheme::godunov_weno3:
      phi_L = weno3_face(v[0], v[1], v[2]);
      phi_R = weno3_face(v[3], v[2], v[1]);
      break;
    case Scheme::godunov_muscl:
      switch (limiter_) {
        case Limiter::minmod:
          phi_L = muscl_face<Limiter::minmod>(v[0], v[1], v[2]);
          phi_R = muscl_face<Limiter::minmod>(v[3], v[2], v[1]);
          break;
        case Limiter::van_leer:
          phi_L = muscl_face<Limiter::van_leer>(v[0], v[1], v[2]);
          phi_R = muscl_face<Limiter::van_leer>(v[3], v[2], v[1]);
          break;
        case Limiter::mc:
          phi_L = muscl_face<Limiter::mc>(v[0], v[1], v[2]);
          phi_R = muscl_face<Limiter::mc>(v[3], v[2], v[1]);
          break;
      }
      break;
  }
  return godunov_flux(q_face_[j], phi_L, phi_R);
}

void SegregationRhs::face_flux_jacobian(std::span<const double> phi, std::vector<double>& dG) const {
  const int n = cells();
  constexpr int W = stencil_width, O = stencil_offset;
  dG.assign(W * static_cast<std::size_t>(n + 1), 0.0);
  constexpr double sigma = 1e-8;
  if (scheme_ == Scheme::central4) {
    // G_j = q F(value) - D slope / dz, both linear in the stencil's cells: exact derivatives.
    for (int j = 1; j < n; ++j) {
      const Central4Stencil s = central4_stencil(j);
      const double dF = q_face_[j] * (1.0 - 2.0 * central4_face(s, phi).value);
      for (int m = 0; m < 4; ++m)
        dG[W * j + (s.first + m - j + O)] = dF * s.value[m] - D_face_[j] * s.slope[m] * inv_dz_;
    }
    return;
  }
  const int first_m = bandwidth() == 1 ? 1 : 0, last_m = bandwidth() == 1 ? 2 : 3;
  for (int j = 1; j < n; ++j) {
    int cell[4];
    double v[4];
    for (int m = 0; m < 4; ++m) {
      cell[m] = std::clamp(j - 2 + m, 0, n - 1);
      v[m] = phi[cell[m]];
    }
    const double G0 = segregation_face_flux(j, v);
    for (int m = first_m; m <= last_m; ++m) {
      const int k = j - 2 + m;
      if (k < 0 || k >= n) continue;
      double w[4];
      for (int r = 0; r < 4; ++r) w[r] = v[r] + (cell[r] == k ? sigma : 0.0);
      dG[W * j + m + (O - 2)] = (segregation_face_flux(j, w) - G0) / sigma;
    }
    // Diffusive part of G_j = -D_j (phi_j - phi_{j-1}) / dz.
    dG[W * j + O - 1] += D_face_[j] * inv_dz_;
    dG[W * j + O] -= D_face_[j] * inv_dz_;
  }
}

void SegregationRhs::segregation(std::span<const double> phi, std::span<double> dphi_dt) const {
  compute_segregation_fluxes(phi);
  const double* f = flux_.data();
  for (int i = 0; i < cells(); ++i) dphi_dt[i] = -(f[i + 1] - f[i]) * inv_dz_;
}

void SegregationRhs::diffusion(std::span<const double> phi, std::span<double> dphi_dt) const {
  if (scheme_ == Scheme::central4)  // its diffusion is not the tridiagonal operator IMEX solves
    throw std::invalid_argument("pde: the central4 scheme has no IMEX split (use cvode)");
  // Diffusive flux -D dphi/dz at interior faces; D_face_ is zero at the walls.
  const int n = cells();
  const double* p = phi.data();
  const double* D = D_face_.data();
  double lower = 0.0;  // D (phi_i - phi_{i-1}) at the face below cell i, times 1/dz^2 later
  for (int i = 0; i < n; ++i) {
    const double upper = (i + 1 < n) ? D[i + 1] * (p[i + 1] - p[i]) : 0.0;
    dphi_dt[i] = (upper - lower) * inv_dz2_;
    lower = upper;
  }
}

void SegregationRhs::operator()(std::span<const double> phi, std::span<double> dphi_dt) const {
  const int n = cells();
  if (scheme_ == Scheme::central4) {
    central4_fluxes(phi, true);
    const double* G = flux_.data();
    for (int i = 0; i < n; ++i) dphi_dt[i] = -(G[i + 1] - G[i]) * inv_dz_;
    return;
  }
  compute_segregation_fluxes(phi);
  const double* p = phi.data();
  const double* f = flux_.data();
  const double* D = D_face_.data();
  // Total flux G at each face, combined before differencing so that both parts telescope
  // together.
  double G_lower = 0.0;
  for (int i = 0; i < n; ++i) {
    const double G_upper = (i + 1 < n) ? f[i + 1] - D[i + 1] * (p[i + 1] - p[i]) * inv_dz_ : 0.0;
    dphi_dt[i] = -(G_upper - G_lower) * inv_dz_;
    G_lower = G_upper;
  }
}

}  // namespace sift::continuum
