#pragma once
// From coarse-grained windows to the verification (DESIGN §4, §5), as named steps, each in its
// own file with its own tests where it is more than a formula:
//   1. fits per window (fit/segregation_fit.hpp) and the state of the flow: steady, still
//      accelerating, or arrested, from the mean downslope velocity; the equilibration time t_e
//      (classify_flow, flow_state.hpp);
//   2. the DEM's profiles on the flow's depth from t_e on and the time to 90% segregation;
//   3. q by the routes: eq. 9 from the fitted B and c and w_l - w = q <phi_s>_l (pooled over the
//      windows from t_e to 90% segregation; pooled_q), the initial slope of the large particles'
//      centre of mass (dz_l/dt = q phi_s0; fit_line, q_routes.hpp), and a nonlinear least-squares
//      fit of the PDE to the DEM's phi_l(z, t) (q, and D; fit_pde, pde_fit.hpp);
//   4. the PDE seeded with the case's q route and the fitted D from the DEM profile at t_e,
//      compared window by window: L1 distance, centres of mass, time to 90% segregation
//      (compare_seeded, seeded_comparison.hpp; the measures in profile_measures.hpp);
//   5. the verdict (judge, verdict.hpp).
// Profiles are compared on the flow's own depth: each window's phi_l(z) is mapped from
// [z_b, z_s] of that window onto [0, h] with h the mean depth after t_e.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sift/continuum/solve.hpp"
#include "sift/coupling/case/case.hpp"
#include "sift/progress.hpp"
#include "sift/cg/accumulator.hpp"
#include "sift/coupling/pipeline/flow_state.hpp"
#include "sift/coupling/pipeline/seeded_comparison.hpp"
#include "sift/fit/segregation_fit.hpp"

namespace sift::coupling {


// NaN where a route could not be evaluated.
struct QRoutes {
  static constexpr double none = std::numeric_limits<double>::quiet_NaN();
  // eq. 9 with B and c pooled over the windows from t_e to 90% segregation; jackknife se
  double q_eq9 = none, q_eq9_se = none;
  double B_pooled = none, c_pooled = none;
  // from the relative velocity itself: w_l - w = q <phi_s>_l, pooled over the same windows
  double q_wrel = none, q_wrel_se = none;
  double q_com = none, q_com_se = none;  // initial slope of the large centre of mass / phi_s0
  double q_pde = none, D_pde = none;     // least-squares fit of the PDE to the DEM history
  double q_pde_se = none, D_pde_se = none;
  bool pde_fit_converged = false;
  bool pde_fit_at_bound = false;  // q or D at the edge of what the history resolves
};

struct Analysis {
  std::vector<fit::WindowFit> transient;  // in time order
  std::optional<fit::WindowFit> steady;
  FlowState state = FlowState::steady;
  std::string state_reason;
  int equilibrated = -1;   // index of the first transient window after equilibration
  double t_e = 0;
  QRoutes q;
  std::optional<Comparison> comparison;
  // A one-species run (n_small or n_large = 0, a control run): the fits and the verdict that
  // need two species are not applicable; the run is complete without them.
  bool one_species = false;
};

// windows: the accumulator's results (transient then steady). g_normal = g cos(theta).
// progress (optional) shows the PDE fit's solves, the analysis's long part.
Analysis analyse(const Case& c, const std::vector<cg::CgWindowResult>& windows, double g_normal,
                 Progress* progress = nullptr);

// The depth-normalised phi_l of one window on `cells` cell centres of [0, 1].
std::vector<double> normalised_profile(const cg::CgFields& f, const fit::FlowDepth& d, int cells);

}  // namespace sift::coupling
