// End-to-end cost of on-the-fly coarse-graining (issue 5: <= 5% of the DEM wall time at one
// sample per 0.01 s on the paper scene). The DEM loop of `sift run` (one Engine::step() at a time,
// asking the accumulator after each) on the settled paper scene, with the case's own CG settings
// (cases/paper-r1.5.toml: Lucy w = d_s, dz = d_s/10, branch split), in three modes:
//   dem        contacts not recorded, no CG: the DEM wall time the target refers to;
//   cg         CG sampling as `sift run` does it: contacts recorded only for the step before a
//              sample, the cg::Frame built into reused buffers, CgAccumulator::add;
//   cg_always  the same with contacts recorded on every step (how `sift run` did it before).
// The paper case is in SI: 0.01 s is 0.01 / sqrt(d_s/g) = 1.279 time units, 12786 steps of
// dt = t_c/50. A second interval of 0.01 time units (100 steps) shows the CG's own cost at a
// sampling rate 128x denser than the target's.
//
//   cg_overhead [--quick]
//
// Every row runs the same number of steps from the same settled state on its own Engine; the rows
// are interleaved round by round, and the overhead is the median over rounds of the ratio to the
// dem row of the same round and thread count (a busy neighbour slows a whole round alike). The CG
// time is also measured directly (clock around the frame building and add()) and set against the
// rest of the same row's wall time: that ratio stays readable when the wall-time ratio is lost
// in the noise of a shared machine (where a neighbour's load can stall a 2-thread DEM step). Prints `cg_overhead key=value ...` lines
// and writes its table into docs/performance.md.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "bench_cli.hpp"
#include "performance_doc.hpp"
#include "sift/coupling/case/case_reader.hpp"
#include "sift/cg/accumulator.hpp"
#include "sift/coupling/pipeline/engine_frame.hpp"
#include "sift/dem/engine.hpp"

using namespace sift;
using namespace sift::coupling;
using clock_type = std::chrono::steady_clock;

namespace {

enum class Mode { dem, cg, cg_always };
const char* mode_name(Mode m) {
  return m == Mode::dem ? "dem" : (m == Mode::cg ? "cg" : "cg_always");
}

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

struct Row {
  int threads;
  double interval;  // sample interval, scaled time units
  Mode mode;
  long long steps;
  std::unique_ptr<dem::Engine> engine;
  std::unique_ptr<cg::CgAccumulator> acc;
  cg::Frame frame;
  std::vector<double> wall_s, cg_s;
  std::vector<long> samples;

  // One round: `steps` steps the way run_case takes them.
  void run() {
    dem::Engine& e = *engine;
    const double dt = e.dt();
    double in_cg = 0.0;
    long taken = 0;
    const auto t0 = clock_type::now();
    for (long long s = 0; s < steps; ++s) {
      if (mode == Mode::cg)
        e.set_record_contacts(acc->wants(static_cast<double>(e.step_count() + 1) * dt));
      e.step();
      if (mode != Mode::dem && acc->wants(e.time())) {
        const auto c0 = clock_type::now();
        engine_frame(e, frame);
        acc->add(frame);
        in_cg += seconds_since(c0);
        ++taken;
      }
    }
    wall_s.push_back(seconds_since(t0));
    cg_s.push_back(in_cg);
    samples.push_back(taken);
  }
};

}  // namespace

int main(int argc, char** argv) {
  sift::bench::take_write_docs_flag(argc, argv);
  const bool quick = sift::bench::quick_flag(argc, argv, "cg_overhead");
  const int runs = quick ? 3 : 5;
  const Case c = read_case(std::string(SIFT_SOURCE_DIR) + "/cases/paper-r1.5.toml");
  const double target_interval = c.cg.sample_interval;  // 0.01 s in scaled units
  const double dt = c.dem.time_step;

  // Settle as bench/dem_throughput does: the loose fill falls onto the base and starts to flow,
  // at a larger step (t_c/12); the measurement continues from that state at the case's dt.
  dem::DemParams settle = c.dem;
  settle.time_step = c.dem.contact_time / 12.0;
  settle.threads = 2;
  const double settle_time = quick ? 8.0 : 15.0;
  const auto t_settle = clock_type::now();
  dem::Engine settled(settle);
  settled.advance(static_cast<long long>(settle_time / settle.time_step));
  dem::State state = settled.save_state();
  fmt::print("# settled the paper scene for t = {} in {:.1f} s ({} particles); sample interval "
             "0.01 s = {:.4f} time units = {:.0f} steps\n",
             settle_time, seconds_since(t_settle), settled.n_particles(), target_interval,
             target_interval / dt);
  std::fflush(stdout);

  std::vector<Row> rows;
  for (int threads : {1, 2})
    for (double interval : {target_interval, 0.01}) {
      // Whole sample intervals, so that every round of a row takes the same number of samples.
      const long long per_sample = static_cast<long long>(std::llround(interval / dt));
      const long long steps = per_sample * (interval == target_interval ? 1 : 20);
      for (Mode mode : {Mode::dem, Mode::cg, Mode::cg_always}) {
        dem::DemParams p = c.dem;
        p.threads = threads;
        state.threads = threads;
        Row row{threads, interval, mode, steps, std::make_unique<dem::Engine>(p), nullptr, {}, {},
                {}, {}};
        row.engine->restore_state(state);
        row.engine->set_record_contacts(mode == Mode::cg_always);
        cg::CgParams cg = c.cg;
        cg.sample_interval = interval;
        row.acc = std::make_unique<cg::CgAccumulator>(cg);
        rows.push_back(std::move(row));
      }
    }
  for (Row& r : rows) {  // warm-up: caches, the first neighbour-list rebuilds, the CG grid
    const long long steps = r.steps;
    r.steps = std::min<long long>(steps, 1000);
    r.run();
    r.steps = steps;
    r.wall_s.clear(), r.cg_s.clear(), r.samples.clear();
  }
  for (int round = 0; round < runs; ++round)
    for (Row& r : rows) r.run();

  std::string md =
      "End-to-end cost of on-the-fly coarse-graining (`bench/cg_overhead`): the `sift run` DEM "
      "loop on the paper scene (cases/paper-r1.5.toml, settled for t = " +
      fmt::format("{}", settle_time) +
      ", so flowing; Lucy w = d_s, dz = d_s/10, branch split), DEM alone (`dem`, contacts not "
      "recorded) against DEM + CG (`cg`: contacts recorded only for the step before a sample; "
      "`cg_always`: recorded every step). Target interval 0.01 s = " +
      fmt::format("{:.4f}", target_interval) +
      " time units; 0.01 time units is a 128x denser stress case. Overhead: median over " +
      std::to_string(runs) +
      " interleaved rounds of the wall-time ratio to `dem` in the same round; direct: median of the "
      "clocked CG time (frame + add) over the rest of the same round's wall time. CG on one thread "
      "(cg.threads = 1, as `sift run --threads` leaves it). Shared 2-core machine, 1-minute load "
      "average at the end " +
      sift::bench::load_average() +
      ".\n\n"
      "| threads | sample interval | steps | mode | samples | median s | overhead (wall) | "
      "CG ms / sample | overhead (direct) |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    const Row& base = *std::find_if(rows.begin(), rows.end(), [&](const Row& b) {
      return b.threads == r.threads && b.interval == r.interval && b.mode == Mode::dem;
    });
    std::vector<double> ratio;
    for (std::size_t k = 0; k < r.wall_s.size(); ++k) ratio.push_back(r.wall_s[k] / base.wall_s[k]);
    const double overhead = 100.0 * (median(ratio) - 1.0);
    const long samples = r.samples.front();
    const double cg_ms = samples > 0 ? 1e3 * median(r.cg_s) / static_cast<double>(samples) : 0.0;
    std::vector<double> own;  // CG time over the rest of the same round's wall time
    for (std::size_t k = 0; k < r.wall_s.size(); ++k) own.push_back(r.cg_s[k] / (r.wall_s[k] - r.cg_s[k]));
    const double direct = 100.0 * median(own);
    const std::string interval = r.interval == target_interval
                                     ? fmt::format("0.01 s = {:.3f}", r.interval)
                                     : fmt::format("{:.2f}", r.interval);
    fmt::print("cg_overhead threads={} interval={:.4f} steps={} mode={} samples={} median_s={:.4f} "
               "overhead_pct={:.2f} cg_ms_per_sample={:.3f} direct_pct={:.3f} load={}\n",
               r.threads, r.interval, r.steps, mode_name(r.mode), samples, median(r.wall_s),
               overhead, cg_ms, direct, sift::bench::load_average());
    md += fmt::format("| {} | {} | {} | {} | {} | {:.3f} | {} | {} | {} |\n", r.threads, interval,
                      r.steps, mode_name(r.mode), samples, median(r.wall_s),
                      r.mode == Mode::dem ? "-" : fmt::format("{:+.2f}%", overhead),
                      r.mode == Mode::dem ? "-" : fmt::format("{:.2f}", cg_ms),
                      r.mode == Mode::dem ? "-" : fmt::format("{:.3f}%", direct));
  }
  bench::update_performance_section("cg_overhead", md);
  return 0;
}
