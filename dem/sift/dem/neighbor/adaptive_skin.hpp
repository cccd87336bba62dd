#pragma once
// The Verlet skin that makes a step cheapest, chosen anew at each list build from how long the
// last list was kept (DemParams::adaptive_skin; dem.skin is then the largest skin).
//
// A list built with skin s is kept for n = k s steps: what ends it is the particles' deviation
// from the mean flow (FlowReference), and over one list's life those deviations are ballistic,
// so n grows linearly with s (measured from 0.1 to 0.4 d_s on the soft paper scene, 0.025 to
// 0.2 d_s on the stiff one; docs/performance.md). k, steps per unit skin, is a property of the
// flow and the time step (145 per d_s on the soft paper scene in flow, 2 690 on the stiff one).
// A step then costs about P0 + P1 s (the listed pairs inside the skin, swept at every step) plus
// B / (k s) (one build every k s steps), least at
//     s* = sqrt(C / k),  C = B / P1,
// where the builds' share of the time equals the skin pairs' share. C = 9 d_s steps was measured
// on the two paper scenes (best skins 0.3 and 0.05 d_s, the cost within 2% over 0.2-0.3 and
// 0.035-0.07 d_s). Each build moves the skin half-way (geometrically) towards the s* of the
// last interval, between a tenth of the largest skin and the largest: the intervals scatter
// from build to build, and the cost is flat near s*.
//
// The lists stay exact whatever the skin: FlowReference::Bound::holds rebuilds before any
// unlisted pair can touch. Only the cost and the order of the force sums (the particles are
// re-sorted at each build) depend on it.
#include <algorithm>
#include <cmath>

namespace sift::dem {

struct AdaptiveSkin {
  static constexpr double build_cost = 9.0;     // C = B / P1 [d_s steps]
  static constexpr double smallest_share = 0.1; // of the largest skin

  double largest = 0.2;  // dem.skin [d_s]

  // The skin of the next build, after a list with `skin` kept for `steps` (>= 1) steps.
  double next(double skin, long long steps) const {
    const double per_skin = static_cast<double>(steps) / skin;  // k
    return within_bounds(std::sqrt(skin * std::sqrt(build_cost / per_skin)));
  }
  // Where next() settles in a flow whose lists last per_skin (k) steps per unit skin.
  double settled(double per_skin) const { return within_bounds(std::sqrt(build_cost / per_skin)); }

 private:
  double within_bounds(double skin) const {
    return std::clamp(skin, smallest_share * largest, largest);
  }
};

}  // namespace sift::dem
