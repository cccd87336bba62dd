#pragma once
// Analysis step 1: the state of the flow from its mean downslope velocity per transient window,
// and the window from which it counts as equilibrated (t_e).
#include <cstddef>
#include <string>
#include <vector>

#include "sift/coupling/case/case.hpp"

namespace sift::coupling {

// too_short: fewer transient windows than a judgement needs (a run cut short, not a stopped flow).
enum class FlowState { steady, accelerating, arrested, too_short };
std::string flow_state_name(FlowState s);

// The thresholds, named (DESIGN §4; not case keys: they decide whether a verdict is possible at
// all, not how strict it is).
struct FlowStateRule {
  static constexpr std::size_t min_windows = 4;      // fewer transient windows: no judgement
  static constexpr double arrested_speed = 0.05;     // sqrt(g d_s): below this at the end, arrested
  static constexpr double steady_change = 0.05;      // relative rise of the last quarter of the
                                                     // windows over the quarter before: accelerating
  static constexpr double equilibrated_fraction = 0.9;  // t_e: first window at 90% of the final speed
  static constexpr int windows_after_equilibrium = 2;   // the comparison needs this many after t_e
};

struct FlowStateResult {
  FlowState state = FlowState::too_short;
  std::string reason;
  int equilibrated = -1;  // index of the first equilibrated window; -1 unless steady
};

// u: the mean downslope velocity of each transient window, in time order (sqrt(g d_s)); the
// thresholds are in those units, the reason's speeds in the case's (m/s in an SI case).
FlowStateResult classify_flow(const std::vector<double>& u, const Units& units = {});

}  // namespace sift::coupling
