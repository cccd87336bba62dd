#include "sift/coupling/pipeline/flow_state.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <numeric>
#include <span>

namespace sift::coupling {

std::string flow_state_name(FlowState s) {
  switch (s) {
    case FlowState::steady: return "steady";
    case FlowState::accelerating: return "accelerating";
    case FlowState::arrested: return "arrested";
    case FlowState::too_short: return "too short to judge";
  }
  return "?";
}

FlowStateResult classify_flow(const std::vector<double>& u, const Units& units) {
  using R = FlowStateRule;
  FlowStateResult r;
  const char* unit = units.si ? "m/s" : "sqrt(g d_s)";
  auto speed = [&](double v) { return units.to_user(v, Dim::velocity); };
  const std::size_t n = u.size();
  if (n < R::min_windows) {
    r.reason = fmt::format("only {} transient windows with samples; need at least {}", n, R::min_windows);
    return r;
  }
  auto mean = [](std::span<const double> v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  };
  const std::size_t q4 = std::max<std::size_t>(1, n / 4);
  const double u_last = mean(std::span(u).last(q4));
  const double u_before = mean(std::span(u).subspan(n - 2 * q4, q4));
  if (!(u_last > R::arrested_speed)) {
    r.state = FlowState::arrested;
    r.reason = fmt::format("mean velocity {:.3g} {} at the end: the flow stopped", speed(u_last), unit);
    return r;
  }
  if ((u_last - u_before) / u_last > R::steady_change) {
    r.state = FlowState::accelerating;
    r.reason = fmt::format(
        "mean velocity still rising: {:.3g} -> {:.3g} {} over the last windows", speed(u_before),
        speed(u_last), unit);
    return r;
  }
  r.state = FlowState::steady;
  r.reason = fmt::format("mean velocity {:.3g} {}, changing {:.1f}% at the end", speed(u_last),
                         unit, 100 * (u_last - u_before) / u_last);
  for (std::size_t k = 0; k < n; ++k)
    if (u[k] >= R::equilibrated_fraction * u_last) {
      r.equilibrated = static_cast<int>(k);
      break;
    }
  // The PDE needs a state to start from and later windows to compare with.
  if (r.equilibrated < 0 || r.equilibrated + R::windows_after_equilibrium >= static_cast<int>(n)) {
    r.state = FlowState::accelerating;
    r.reason = "the flow equilibrates too late to leave windows for the comparison";
    r.equilibrated = -1;
  }
  return r;
}

}  // namespace sift::coupling
