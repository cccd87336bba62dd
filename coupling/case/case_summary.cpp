#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sift/coupling/case/case_summary.hpp"

namespace sift::coupling {

// What a run does, counted, at the costs `sift run` measured on this 2-core machine class
// (docs/performance.md, "What sift check estimates"): every step costs step_cost per particle,
// every neighbour-list build build_cost per particle, and a flowing chute rebuilds about
// builds_per_time times per sqrt(d_s/g) at skin 0.2 d_s (the trigger is a particle's deviation
// from the mean flow reaching about skin/2, so builds scale as 1/skin; at most one per step).
// The costs include the coarse-graining. A second thread gives thread_gain of a core; the
// monolayer base adds about 0.7 particles per unit of base area.
struct RunCost {
  static constexpr double step_cost = 7.5e-8;   // s per particle-step, one thread
  static constexpr double build_cost = 6.9e-7;  // s per particle-build, one thread
  static constexpr double builds_per_time = 30.0;
  static constexpr double thread_gain = 0.55;
};

DemWork estimated_dem_work(const Case& c) {
  const auto& d = c.dem;
  DemWork w;
  w.steps = std::ceil(d.t_end / d.time_step);
  w.builds = std::min(w.steps, RunCost::builds_per_time * (0.2 / d.skin) * d.t_end);
  const double base = 0.7 * d.length * d.width * d.base_layers;
  const double n = d.n_small + d.n_large + base;
  const double speedup = 1.0 + RunCost::thread_gain * (std::max(1, d.threads) - 1);
  w.seconds = n * (w.steps * RunCost::step_cost + w.builds * RunCost::build_cost) / speedup;
  return w;
}


std::string case_summary(const Case& c) {
  const auto& d = c.dem;
  std::string s;
  if (c.units.si) {
    s += fmt::format("# SI case: length scale d_s = {} m, time scale sqrt(d_s/g) = {:.6g} s, "
                     "mass scale {:.6g} kg\n",
                     c.units.length(), c.units.time(), c.units.mass());
  } else {
    s += "# scaled case: lengths in d_s, times in sqrt(d_s/g), masses in small-particle mass\n";
  }
  const double steps = std::ceil(d.t_end / d.time_step);
  const double lnr = std::log(d.restitution);
  const double kn = 0.5 * (std::numbers::pi * std::numbers::pi + lnr * lnr) /
                    (d.contact_time * d.contact_time);  // small-small: reduced mass 1/2
  s += fmt::format("# dem: {} small + {} large flowing, dt = t_c/{:.4g} = {:.4g} (scaled), "
                   "{:.4g} steps, k_n(small-small) = {:.4g}\n",
                   d.n_small, d.n_large, d.contact_time / d.time_step, d.time_step, steps, kn);
  const DemWork w = estimated_dem_work(c);
  s += fmt::format("# estimated DEM wall time: {:.3g} s on {} thread(s) ({:.4g} steps, about {:.3g} "
                   "neighbour-list builds; sift engine, this machine class)\n",
                   w.seconds, d.threads, w.steps, w.builds);
  return s;
}

}  // namespace sift::coupling
