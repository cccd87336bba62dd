#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sift/cg/accumulator.hpp"
#include "sift/cg/sample_cost.hpp"
#include "sift/cg/kernels/kernel.hpp"
#include "sift/coupling/case/case_summary.hpp"
#include "sift/coupling/pipeline/flow_state.hpp"
#include "sift/dem/neighbor/adaptive_skin.hpp"

namespace sift::coupling {

namespace {

// What a run does, counted: every step costs step_cost per particle, every neighbour-list build
// build_cost per particle (one thread, coarse-graining included), and a flowing chute rebuilds
// about builds_per_time times per sqrt(d_s/g) at skin 0.2 d_s (the trigger is a particle's
// deviation from the mean flow reaching about skin/2, so builds scale as 1/skin; at most one per
// step; measured 12-34, 30 is the paper's soft scene). On two threads, from a host's
// full_gain_particles up, the steps gain step_gain and a build costs build_penalty times its
// one-thread cost: a fit to the measured runs (the soft scene's many builds made its runs slower
// than the steps' gain alone predicts), not a phase the profile shows. Below the host's
// gain_from_particles a scene costs on two threads what it costs on one (its threads spend
// their time passing cache lines between the two cores; the quick case ran slower on two), and
// between the two counts the estimate is interpolated. These are the costs of nine runs on a
// 2-core AVX-512 host (Zen 5) with the engine of 2026-12-17 (docs/performance.md, "What sift
// check estimates, recalibrated on nine runs"); each host class scales them (HostFactors).
struct RunCost {
  static constexpr double step_cost = 4.7e-8;   // s per particle-step, one thread
  static constexpr double build_cost = 4.7e-7;  // s per particle-build, one thread
  static constexpr double builds_per_time = 30.0;
  static constexpr double step_gain = 1.78;
  static constexpr double build_penalty = 1.45;
};

// A host class's costs with the engine of its last calibration: the steps' and the builds'
// costs of RunCost times step[k] and build[k] (k = 0: one thread, 1: two), and the particle
// counts between which the two-thread estimate passes from the one-thread cost to the full
// gain. The builds' term carries the soft flow's extra cost per step (it is a fit, as above).
struct HostFactors {
  double step[2], build[2];
  double gain_from_particles, full_gain_particles;
  const char* name;      // as `sift check` names the host
  const char* accuracy;  // what the calibration's own runs showed
};

// Zen 5, AVX-512, the engine of 2026-12-25, second session (docs/performance.md, "The
// rebuild's passes, and the forces kept in their records"). Fitted exactly to the soft and the
// stiff paper case to 4 s, on each thread count; checked against the soft case to 100 s on two
// threads and the demo and the quick case on one and two (performance.md's table). Two
// threads gain nothing here up to the demo's 1 107 particles (they ran it at 0.96x one
// thread's speed, the quick case's 373 at about 0.5x) and the full gain at the paper scene's
// 6 742; where between the ramp ends was not measured. The host's two-thread speed changes
// by up to 20% from one hour to the next (performance.md): the fit is of one hour.
constexpr HostFactors zen5_avx512{
    {0.453, 0.469}, {1.061, 0.495}, 1100, 6000, "AVX-512 (Zen 5)",
    "the paper scene's runs within 10%, small scenes' on one thread within 15%"};

// Zen 3, AVX2 only (the DEM's SIMD loops at half the width), the engine of 2026-12-18, second
// session (docs/performance.md, "sift check on this engine; the paper cases' runs"). Two
// threads: fitted exactly to the soft and the stiff paper case to 4 s. One thread: the previous
// engine's fit (the quick case and the soft paper case to 4 s) scaled by the soft case's
// measured change, 224.0 s against 248.0 s (an exact fit to that engine's two runs gave a stiff
// 4-s run 25% below the bench's 2-to-1-thread ratio). The gain ramps from the quick case's 373
// particles (two threads at 0.82 of one thread's speed) to the demo's 1 107.
constexpr HostFactors zen3_avx2{
    {0.84, 0.75}, {1.85, 1.00}, 373, 1107, "AVX2 (Zen 3; this CPU has no AVX-512)",
    "the paper scene's runs within 15%, small scenes' within a factor 1.3"};

const HostFactors& factors(EstimateHost host) { return host.avx512 ? zen5_avx512 : zen3_avx2; }

// The skin the runs settle at, and what it changes. The costs above were measured at skin
// 0.2 d_s. A list lasts k s steps, k = 1 / (builds_per_time 0.2 dt) in this count, so with
// dem.adaptive_skin the engine settles at AdaptiveSkin's sqrt(C / k) within its bounds
// (neighbor/adaptive_skin.hpp), and the builds scale as 1/skin. The same cost model says what a
// step saves at a smaller skin: the listed pairs inside the skin cost P1 = build_cost / C per
// particle-step and d_s of skin (C = B / P1), here 16% of a step at the stiff paper scene's
// 0.058 d_s (measured: 10-12%; build_cost also carries the soft flow's extra cost per step, and
// the AVX2 factors scale this term with the steps': the four-run fit below absorbs both). The
// same term makes a fixed skin above 0.2 cost more per step, which was not measured.
double settled_skin(const dem::DemParams& d) {
  if (!d.adaptive_skin) return d.skin;
  const double per_skin = 1.0 / (RunCost::builds_per_time * 0.2 * d.time_step);  // k
  return dem::AdaptiveSkin{d.skin}.settled(per_skin);
}

// Flowing particles and the monolayer base's (about 0.7 per unit of base area).
double counted_particles(const dem::DemParams& d) {
  return d.n_small + d.n_large + 0.7 * d.length * d.width * d.base_layers;
}

}  // namespace

EstimateHost this_host() {
  EstimateHost host;
#if defined(__x86_64__)
  host.avx512 = __builtin_cpu_supports("avx512f");
#endif
  return host;
}

DemWork estimated_dem_work(const Case& c, EstimateHost host) {
  const auto& d = c.dem;
  DemWork w;
  w.steps = std::ceil(d.t_end / d.time_step);
  const double skin = settled_skin(d);
  w.builds = std::min(w.steps, RunCost::builds_per_time * (0.2 / skin) * d.t_end);
  const double n = counted_particles(d);
  const HostFactors& f = factors(host);
  const double step_cost = std::max(
      0.5 * RunCost::step_cost,
      RunCost::step_cost - RunCost::build_cost / dem::AdaptiveSkin::build_cost * (0.2 - skin));
  w.steps_seconds = n * w.steps * step_cost * f.step[0];
  w.builds_seconds = n * w.builds * RunCost::build_cost * f.build[0];
  if (d.threads > 1) {  // more than two threads were never measured here: counted as two
    const double steps2 = n * w.steps * step_cost / RunCost::step_gain * f.step[1];
    const double builds2 =
        n * w.builds * RunCost::build_cost * RunCost::build_penalty * f.build[1];
    const double from = f.gain_from_particles, full = f.full_gain_particles;
    const double ramp = std::clamp((n - from) / (full - from), 0.0, 1.0);
    w.steps_seconds += ramp * (steps2 - w.steps_seconds);
    w.builds_seconds += ramp * (builds2 - w.builds_seconds);
  }
  w.seconds = w.steps_seconds + w.builds_seconds;
  return w;
}

double estimated_profile_nodes(const Case& c) {
  const auto& d = c.dem;
  const double v_flow = (d.n_small + d.n_large * std::pow(d.size_ratio, 3)) * std::numbers::pi / 6.0;
  const double height = v_flow / (d.fill_fraction * d.length * d.width) + d.base_layers +
                        d.size_ratio + 6 * c.cg.width;
  return height / c.cg.dz;
}

CgWork estimated_cg_work(const Case& c) {
  // Contacts per particle (base included) in a flowing chute frame: 3.7 on the paper scene's
  // (bench/cg_cost's synthetic frame: 23 698 contacts, 6 481 particles).
  constexpr double contacts_per_particle = 3.7;
  CgWork w;
  w.samples = std::floor(c.dem.t_end / c.cg.sample_interval + 1e-6) + 1;
  w.nodes = estimated_profile_nodes(c);
  w.items = counted_particles(c.dem) * (1 + contacts_per_particle);
  // The sampler's threads: cg.threads (0: all there are), at most the cores; counted as two
  // at most, the cores of the host the costs were measured on (so the estimate stays a function
  // of the case).
  constexpr int measured_cores = 2;
  const int threads = c.cg.threads > 0 ? std::min(c.cg.threads, measured_cores) : measured_cores;
  const cg::SampleCost one = cg::sample_cost(c.cg, w.items, w.nodes, c.cg.dz, threads);
  w.binned = one.binned;
  w.terms = w.samples * one.terms;
  w.seconds = w.samples * one.seconds;
  return w;
}

std::string case_summary(const Case& c, EstimateHost host) {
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
  const DemWork w = estimated_dem_work(c, host);
  const HostFactors& f = factors(host);
  s += fmt::format("# estimated DEM wall time: {:.3g} s on {} thread(s) ({:.3g} s in {:.4g} steps, "
                   "{:.3g} s in about {:.3g} neighbour-list builds; sift engine, at costs measured "
                   "on a 2-core {} host: {})\n",
                   w.seconds, d.threads, w.steps_seconds, w.steps, w.builds_seconds, w.builds,
                   f.name, f.accuracy);
  const CgWork cw = estimated_cg_work(c);
  s += fmt::format("# estimated coarse-graining wall time of the samples: {:.3g} s ({:.4g} samples "
                   "on about {:.0f} profile nodes, point terms {}; {:.3g} kernel terms in all, at "
                   "costs measured on a 2-core Zen 3 host)\n",
                   cw.seconds, cw.samples, cw.nodes,
                   cw.binned ? "binned by cell" : "point by point", cw.terms);
  // The flow's state is judged from the transient windows: with fewer than the rule needs, a
  // run does all its DEM and then ends "too short to judge" (exit 1).
  std::size_t transient = 0;
  for (const cg::TimeWindow& tw : cg::make_windows(c.cg)) transient += tw.steady ? 0 : 1;
  if (transient < FlowStateRule::min_windows)
    s += fmt::format("# note: cg.windows gives {} transient window(s) and the flow's state needs at "
                     "least {}: `sift run` would end \"too short to judge\" (exit 1) after the "
                     "whole DEM; a smaller cg.windows.length or a later cg.windows.stop gives more\n",
                     transient, FlowStateRule::min_windows);
  const double n = counted_particles(d);
  if (d.threads > 1 && n < f.gain_from_particles)
    s += fmt::format("# note: {:.0f} particles gain nothing from a second thread on the measured "
                     "host (the quick case ran 2x slower on two): dem.threads = 1 is faster\n", n);
  return s;
}

}  // namespace sift::coupling
