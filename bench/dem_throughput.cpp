// DEM throughput on the settled paper chute (DESIGN §9): particle-steps per second for 1 and 2
// OpenMP threads, on the paper scene (6481 flowing particles on an 83.3 x 5 base) and on a 4x
// longer copy of it (linear scaling), with contact recording off and on.
//
//   dem_throughput [--quick] [--from RUN.ckpt.h5 [--only-from [--threads N]]]
//
// --from adds the real workload: the state of a `sift run` checkpoint (a flow as it is at that
// point of the run, with its own case's parameters, springs and reference flow), so that bench
// and run can be compared on the same scene. --only-from measures that workload alone (no
// settling, no synthetic rows, no table for docs/performance.md), on 1 and 2 threads or, with
// --threads, on N only (one row to profile, or to time two builds against each other).
//
// Prints `dem_throughput scene=... threads=... particles=... steps=... median_s=...
// particle_steps_per_s=...` per measurement, `dem_throughput scene=... speedup_2_over_1=...` per
// scene measured on 1 and 2 threads, and (with --write-docs) writes the table into
// docs/performance.md.
#include "bench_cli.hpp"
#include "checkpoint_workload.hpp"
#include "paper_chute.hpp"
#include "performance_doc.hpp"
#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/io/checkpoint.hpp"
#include "sift/dem/engine.hpp"

#include <cstdlib>
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

using namespace sift::dem;

namespace {

struct Row {
  std::string scene;
  int threads;
  bool record;
  long long steps;
  std::unique_ptr<Engine> engine;
  std::vector<double> times;
  double median_s = 0, rate = 0;
  long long steps0 = 0, rebuilds0 = 0;  // the engine's counters when the timed runs began
};

// A row from a checkpoint's state: the case's parameters, the flow exactly as stored.
Row checkpoint_row(const std::string& name, const DemParams& params, const State& state,
                   int threads, long long steps) {
  DemParams p = params;
  p.threads = threads;
  Row row{name, threads, false, steps, std::make_unique<Engine>(p), {}};
  row.engine->restore_state(state);
  row.engine->set_record_contacts(false);
  row.engine->advance(steps / 4);
  return row;
}

Row make_row(const std::string& name, const DemParams& params, const Scene& scene, int threads,
             bool record, long long steps) {
  DemParams p = params;
  p.threads = threads;
  Row row{name, threads, record, steps, std::make_unique<Engine>(p, scene), {}};
  row.engine->set_record_contacts(record);
  row.engine->advance(steps / 4);  // warm caches and let the first rebuilds happen
  return row;
}

// One timed run of every row per round, so that a noisy neighbour slows all rows alike.
void measure(std::vector<Row>& rows, int runs) {
  for (auto& row : rows) {
    row.steps0 = row.engine->step_count();
    row.rebuilds0 = row.engine->rebuild_count();
  }
  for (int r = 0; r < runs; ++r)
    for (auto& row : rows) {
      const auto t0 = std::chrono::steady_clock::now();
      row.engine->advance(row.steps);
      row.times.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  for (auto& row : rows) {
    std::vector<double> t = row.times;
    std::sort(t.begin(), t.end());
    row.median_s = t[t.size() / 2];
    const Engine& e = *row.engine;
    row.rate = e.n_particles() * row.steps / row.median_s;
    fmt::print("dem_throughput scene={} threads={} contacts={} particles={} steps={} median_s={:.4f} "
               "particle_steps_per_s={:.4g} rebuild_interval={:.1f} load={}\n",
               row.scene, row.threads, row.record ? "on" : "off", e.n_particles(), row.steps,
               row.median_s, row.rate,
               double(e.step_count() - row.steps0) /
                   std::max<long long>(1, e.rebuild_count() - row.rebuilds0),
               sift::bench::load_average());
  }
  // The two-thread speedup of each scene measured on 1 and 2 threads: the median of the rounds'
  // own ratios (the two runs of a round are seconds apart, so a drift of the host between rounds
  // cancels), beside the ratio of the medians.
  for (const auto& one : rows)
    for (const auto& two : rows)
      if (one.threads == 1 && two.threads == 2 && one.scene == two.scene &&
          one.record == two.record && one.steps == two.steps) {
        std::vector<double> ratio;
        for (std::size_t r = 0; r < one.times.size(); ++r)
          ratio.push_back(one.times[r] / two.times[r]);
        std::sort(ratio.begin(), ratio.end());
        fmt::print("dem_throughput scene={} contacts={} speedup_2_over_1={:.3f} "
                   "(rounds {:.3f}-{:.3f}; ratio of the medians {:.3f})\n",
                   one.scene, one.record ? "on" : "off", ratio[ratio.size() / 2], ratio.front(),
                   ratio.back(), two.rate / one.rate);
      }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  sift::bench::take_write_docs_flag(argc, argv);
  const std::string from = sift::bench::take_value_option(argc, argv, "--from");
  const bool only_from = sift::bench::take_flag(argc, argv, "--only-from");
  const std::string threads_option = sift::bench::take_value_option(argc, argv, "--threads");
  const bool quick = sift::bench::quick_flag(argc, argv, "dem_throughput",
                                             " [--from RUN.ckpt.h5 [--only-from [--threads N]]]");
  if (only_from && from.empty()) {
    fmt::print(stderr, "dem_throughput: --only-from needs --from RUN.ckpt.h5\n");
    return 2;
  }
  // --threads N: the checkpoint's workload on N threads only.
  std::vector<int> from_threads{1, 2};
  if (!threads_option.empty()) {
    const int t = std::atoi(threads_option.c_str());
    if (!only_from || t < 1) {
      fmt::print(stderr, "dem_throughput: --threads N (N >= 1) needs --only-from, got '{}'\n",
                 threads_option);
      return 2;
    }
    from_threads = {t};
  }
  const long long steps = quick ? 400 : 2000;
  const int runs = quick ? 3 : 7;

  std::vector<Row> rows;
  std::string from_note;
  if (!from.empty()) {
    const auto w = sift::bench::read_checkpoint_workload(from);
    from_note = " run_flow is " + w.description + ".";
    for (int threads : from_threads)
      rows.push_back(checkpoint_row("run_flow", w.c.dem, w.state, threads, steps));
  }
  if (only_from) {
    measure(rows, runs);
    return 0;
  }

  // Settle: the loose packing falls onto the base and starts to flow.
  const DemParams paper = sift::bench::paper_params();
  const double settle_time = quick ? 8.0 : 15.0;
  const auto settled = sift::bench::settled_paper_chute(settle_time);

  const Scene one = sift::bench::replicate(*settled, 1), four = sift::bench::replicate(*settled, 4);
  // The workload of cases/paper-r1.5-soft.toml: the same flowing packing with the MercuryDPM
  // driver's t_c = 4e-4 s (0.0511 sqrt(d_s/g)) and dt = t_c/50, ten times the stiff step, so
  // particles move ten times farther per step and the lists are rebuilt that much more often.
  DemParams soft = paper;
  soft.contact_time = 4e-4 / std::sqrt(0.0006 / 9.81);
  soft.time_step = soft.contact_time / 50;
  for (int threads : {1, 2}) {
    rows.push_back(make_row("paper", paper, one, threads, false, steps));
    rows.push_back(make_row("paper", paper, one, threads, true, steps));
    rows.push_back(make_row("paper_x4", paper, four, threads, false, steps / 4));
    rows.push_back(make_row("paper_soft", soft, one, threads, false, steps));
  }
  // The checkpoint rows (made first, above) last, as the table has always listed them.
  std::rotate(rows.begin(), rows.begin() + (from.empty() ? 0 : 2), rows.end());
  measure(rows, runs);

  std::string md =
      "DEM throughput (`bench/dem_throughput`): paper chute (theta = 25 deg, d_l/d_s = 1.5, "
      "5000 small + 1481 large on a base of " + std::to_string(settled->n_base()) +
      ", t_c = 0.005, dt = 1e-4, skin 0.2), settled for t = " + fmt::format("{}", settle_time) +
      " after release, so flowing; particle-steps per second counting base particles, median of " +
      std::to_string(runs) + " runs, interleaved" + (quick ? " (--quick)" : "") +
      ". paper_x4 is the same packing copied 4x along x; paper_soft the same packing with "
      "t_c = 4e-4 s (0.0511) and dt = t_c/50 (cases/paper-r1.5-soft.toml)." + from_note +
      " Host: " + sift::bench::host_description() + ", shared; 1-minute load average at the end " +
      sift::bench::load_average() +
      ". Reference: LIGGGHTS 1.20e7 (1 core), 2.56e7 (2 cores) on the paper scene.\n\n"
      "| scene | threads | contacts recorded | particles | steps | median s | particle-steps/s |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows)
    md += fmt::format("| {} | {} | {} | {} | {} | {:.4f} | {:.3g} |\n", r.scene, r.threads,
                      r.record ? "yes" : "no", r.engine->n_particles(), r.steps, r.median_s,
                      r.rate);
  sift::bench::update_performance_section("dem_throughput", md);
  return 0;
}
