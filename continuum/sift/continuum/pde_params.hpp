#pragma once
// Parameters of the 1D segregation PDE (DESIGN §5): the large-particle fraction phi on [0, h],
//   d phi/dt + d/dz [q phi (1 - phi)] = d/dz (D d phi/dz),   zero total flux at z = 0 and z = h.
// Units are whatever the case uses (scaled or SI); only consistency matters here.
#include <string>
#include <vector>

namespace sift::continuum {

// central: F at the mean of the two cell values, second order without a limiter; bounded only
// while the cell Peclet number max|q| dz / min D is at most 2 (then the scheme is an M-matrix).
// central4: fourth-order finite volumes for smooth diffusive solutions: F and D dphi/dz at the
// face's point value and derivative from the four nearest cell averages (one-sided at the faces
// next to a wall); no limiter, so like central it is for resolved diffusive cases; BDF only.
enum class Scheme { godunov_muscl, godunov_weno3, godunov_first_order, central, central4 };
// automatic: erk when D = 0 everywhere, else cvode (BDF) when the cell Peclet number
// max|q| dz / min D is at most PdeParams::peclet_switch, else arkode (IMEX). arkode with D = 0
// runs erk. erk is the explicit SSP Runge-Kutta method at a fixed CFL step (continuum.md).
enum class Integrator { automatic, cvode, arkode, erk };
// Slope limiter of the MUSCL reconstruction (Scheme::godunov_muscl).
enum class Limiter { minmod, van_leer, mc };
enum class InitialKind { uniform, inverse, normal, profile };

// A profile given on points z_k (ascending, covering [0, h]), linearly interpolated.
struct Profile {
  std::vector<double> z;
  std::vector<double> value;
  bool empty() const { return z.empty(); }
};

struct InitialCondition {
  InitialKind kind = InitialKind::uniform;
  double phi_large = 0.5;  // mean large fraction (uniform, inverse, normal)
  Profile profile;         // kind == profile: phi_large(z)
};

struct PdeParams {
  double q = 1.0;      // segregation rate (velocity scale), constant unless q_profile given
  double D = 0.0;      // diffusivity; D = 0 is the hyperbolic Gray-Thornton limit
  double h = 1.0;      // flow depth
  Profile q_profile;   // optional q(z), e.g. q = S * shear_rate(z) (Fan et al. 2014)
  Profile D_profile;   // optional D(z)
  int cells = 200;
  double t_end = 1.0;
  std::vector<double> output_times;  // ascending, in (0, t_end]; empty: 10 equal steps
  Scheme scheme = Scheme::godunov_muscl;
  Integrator integrator = Integrator::automatic;
  double rtol = 1e-6;
  double atol = 1e-9;
  Limiter limiter = Limiter::mc;
  double cfl = 0.45;             // erk: dt = cfl * dz / max|q| (and the explicit diffusion limit)
  double peclet_switch = 4.0;    // automatic: cvode when the cell Peclet number is at most this
  InitialCondition initial;
};

}  // namespace sift::continuum
