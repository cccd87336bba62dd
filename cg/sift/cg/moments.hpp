#pragma once
// The quantities of one frame that are linear in the particles and contacts, on a profile grid:
// per constituent v the density rho^v, momentum p^v, second velocity moment sum m v v phi_i (M2^v)
// and contact stress sigma^{c,v}; and the interaction force beta^s (beta^l = -beta^s exactly).
// Being linear, they are what a time average averages; velocities, fractions and kinetic stresses
// are derived from their means (fields.hpp). Optionally also the analytic z-derivatives of p^v and
// of the contact stress column sigma^{c,v}_{alpha z} (for the balance checks).
//
// Storage is channel-major (one contiguous array of nz values per channel) so that every grid loop
// is a unit-stride axpy.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "sift/cg/binned_points.hpp"
#include "sift/cg/frame.hpp"
#include "sift/cg/profile_grid.hpp"
#include "sift/cg/cg_params.hpp"

namespace sift::cg {

struct Moments {
  // Channel numbering. Second moments are symmetric: xx yy zz xy xz yz. Stress components are
  // (alpha, beta) -> 3 alpha + beta, alpha the force component, beta the branch component.
  static constexpr int per_species = 19;
  static constexpr int rho(int v) { return v * per_species; }
  static constexpr int p(int v, int a) { return v * per_species + 1 + a; }
  static constexpr int m2(int v, int q) { return v * per_species + 4 + q; }
  static constexpr int sigma_c(int v, int a, int b) { return v * per_species + 10 + 3 * a + b; }
  static constexpr int beta_s(int a) { return 2 * per_species + a; }
  static constexpr int linear_channels = 2 * per_species + 3;
  static constexpr int dp(int v, int a) { return linear_channels + 6 * v + a; }
  static constexpr int dsigma_c(int v, int a) { return linear_channels + 6 * v + 3 + a; }
  static constexpr int all_channels = linear_channels + 12;

  ProfileGrid grid;
  bool gradients = false;
  long stride = 0;           // nz plus padding: loops over a support run a fixed length past nz
  std::vector<double> data;  // channels x stride

  Moments() = default;
  Moments(const ProfileGrid& g, bool with_gradients, long padding = 0);

  double* channel(int ch) { return data.data() + static_cast<std::size_t>(ch) * stride; }
  const double* channel(int ch) const {
    return data.data() + static_cast<std::size_t>(ch) * stride;
  }
  double at(int ch, long k) const { return channel(ch)[k]; }

  void set_zero();
  void add(const Moments& other);  // same layout (grid, channels, stride)
  void scale(double s);
};

// Scratch space of sample_moments, one set per thread (per-particle coefficients, step
// increments, node buffers, the thread's partial moments); reusing one workspace across samples
// avoids reallocating it every time.
struct MomentWorkspace {
  // How point terms are summed: the cheaper route for each frame (sample_cost.hpp), or one route
  // always (tests compare the two).
  enum class Route { cheapest, binned, direct };
  Route route = Route::cheapest;
  using Coef = std::array<double, 9>;  // stress coefficient of L(z - z_p), index 3 alpha + beta
  struct Thread {
    std::vector<Coef> own, other;
    std::vector<char> has_other;
    std::vector<Eigen::Vector3d> beta_at_particle;
    std::vector<double> step, cross, z, lbuf, vbuf, dbuf;
    BinnedPoints bins;
    Moments partial;
  };
  std::vector<Thread> threads;
};

// Moments of one frame on grid g (out is reset to g). Throws IoError for an inconsistent frame
// (array sizes, contact indices). Cost: each particle and contact touches only the nodes within
// one cutoff of its points (Lucy with a whole number of nodes per cutoff: only its cell's power
// sums, binned_points.hpp). Runs on CgParams::threads OpenMP threads (default 1; 0: all available,
// at most one per 2000 particles and contacts); results agree across thread counts to round-off
// (the per-thread partial sums are added in a fixed order, so a given count is deterministic).
void sample_moments(const Frame& frame, const CgParams& params, const ProfileGrid& g, Moments& out,
                    bool with_gradients = false);
void sample_moments(const Frame& frame, const CgParams& params, const ProfileGrid& g, Moments& out,
                    MomentWorkspace& work, bool with_gradients = false);

}  // namespace sift::cg
