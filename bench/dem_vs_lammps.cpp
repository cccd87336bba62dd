// sift's engine against LAMMPS on the same settled paper chute, in the same program run: the
// packing of bench/dem_throughput (settled for t = 15 at t_c/12, then dt = 1e-4, t_c = 0.005,
// the stiff paper case), written as a LAMMPS data file with sift's own deck (dem.engine =
// "lammps", docs/engines.md), then the same number of steps on each engine at 1 and 2
// threads / MPI ranks, the engines interleaved run by run. LAMMPS's time is its own "Loop time"
// (no dumps in the timed part: one at each end); sift's the wall time of Engine::advance.
// Neither engine keeps per-contact data in the timed loop (LAMMPS computes its pair/local output
// only for the dumps at the ends), so sift's contact recording is off there, as `sift run` has it
// between coarse-graining samples; a second sift column records every step's contacts (what
// the step before each sample costs), for the price of that output.
//
//   dem_vs_lammps [--quick] [--from RUN.ckpt.h5]   (needs lmp on PATH or $SIFT_LMP; mpirun
//                                                   for 2 ranks)
//
// --from replaces the settled stiff chute by the real workload: the state of a `sift run`
// checkpoint (positions, velocities, spins; the springs start afresh on both engines, since a
// LAMMPS data file carries none) with its own case's parameters, e.g. the soft paper scene in
// steady flow, where lists are rebuilt every ~30 steps instead of every ~700.
//
// Prints `dem_vs_lammps engine=... workers=... median_s=... particle_steps_per_s=...` lines and
// a table with the ratio sift / LAMMPS per worker count. Never writes a tracked file.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <unistd.h>

#include "bench_cli.hpp"
#include "checkpoint_workload.hpp"
#include "paper_chute.hpp"
#include "sift/coupling/lammps/lammps_deck.hpp"
#include "sift/coupling/lammps/lammps_process.hpp"
#include "sift/dem/engine.hpp"

using namespace sift;
namespace fs = std::filesystem;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string from = sift::bench::take_value_option(argc, argv, "--from");
  const bool quick = sift::bench::quick_flag(argc, argv, "dem_vs_lammps", " [--from RUN.ckpt.h5]");
  const auto lmp = coupling::lammps::find_lmp();
  if (!lmp) {
    fmt::print(stderr, "dem_vs_lammps: no lmp (scripts/install-deps --with-lammps, or $SIFT_LMP)\n");
    return 2;
  }
  const long long steps = quick ? 500 : 4000;
  const int runs = quick ? 1 : 3;
  dem::DemParams paper = sift::bench::paper_params();
  std::string what = "the settled stiff paper chute (t_c = 0.005, dt = 1e-4)";
  dem::Scene scene;
  if (from.empty()) {
    scene = sift::bench::replicate(*sift::bench::settled_paper_chute(quick ? 4.0 : 15.0), 1);
  } else {
    const auto w = sift::bench::read_checkpoint_workload(from);
    paper = w.c.dem;
    paper.threads = 1;
    dem::Engine e(paper);
    e.restore_state(w.state);
    scene = sift::bench::replicate(e, 1);
    what = w.description;
  }
  const double particles = static_cast<double>(scene.position.size());

  const fs::path dir = fs::temp_directory_path() / ("sift_dem_vs_lammps_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream data(dir / "scene.data");
    coupling::lammps::write_data_file(data, scene, paper);
    coupling::lammps::Segment seg;
    seg.start_file = "scene.data";
    seg.steps = steps;
    seg.dump_every = steps;
    seg.atoms_dump = "atoms.dump", seg.pairs_dump = "pairs.dump", seg.restart_out = "end.restart";
    std::ofstream deck(dir / "bench.in");
    deck << coupling::lammps::input_deck(paper, scene, seg);
  }
  const std::regex loop_time(R"(Loop time of ([0-9.eE+-]+) on)");
  fmt::print("# {}: {} particles, {} steps per run, median of {} runs, load {}; host: {}\n", what,
             particles, steps, runs, sift::bench::load_average(), sift::bench::host_description());
  fmt::print("| workers | sift [particle-steps/s] | LAMMPS [particle-steps/s] | sift / LAMMPS | "
             "sift, contacts recorded every step | its ratio |\n|---|---|---|---|---|---|\n");
  for (int workers : {1, 2}) {
    std::vector<double> ts, tr, tl;
    for (int r = 0; r < runs; ++r) {
      for (const bool record : {false, true}) {
        dem::DemParams p = paper;
        p.threads = workers;
        dem::Engine e(p, scene);
        e.set_record_contacts(record);
        e.advance(steps / 10);  // warm up: first rebuilds, caches
        const auto t0 = std::chrono::steady_clock::now();
        e.advance(steps);
        (record ? tr : ts)
            .push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }

      const std::string log = (dir / "log.lammps").string();
      const std::string out = (dir / "lmp.out").string();
      const int rc = coupling::lammps::run_process(
          coupling::lammps::lmp_command(*lmp, workers, "bench.in", log), dir.string(), out);
      std::ifstream in(log);
      std::string line;
      double t = -1;
      std::smatch m;
      // The first loop is the benchmark's; the deck's `run 0` before its restart file adds one.
      while (t < 0 && std::getline(in, line))
        if (std::regex_search(line, m, loop_time)) t = std::stod(m[1]);
      if (rc != 0 || t < 0) {
        // The launcher's refusal (mpirun as root, too few slots) says what to do; else LAMMPS's.
        const std::string refusal = coupling::lammps::launcher_refusal(out);
        fmt::print(stderr, "dem_vs_lammps: lmp failed (status {}) on {} worker(s): {}; see {}\n",
                   rc, workers, refusal.empty() ? coupling::lammps::error_from_log(log) : refusal,
                   refusal.empty() ? log : out);
        return 3;
      }
      tl.push_back(t);
    }
    const double rs = particles * steps / median(ts), rl = particles * steps / median(tl);
    const double rr = particles * steps / median(tr);
    fmt::print(stderr, "dem_vs_lammps engine=sift workers={} median_s={:.3f} particle_steps_per_s={:.4g}\n",
               workers, median(ts), rs);
    fmt::print(stderr, "dem_vs_lammps engine=sift_recording workers={} median_s={:.3f} "
               "particle_steps_per_s={:.4g}\n", workers, median(tr), rr);
    fmt::print(stderr, "dem_vs_lammps engine=lammps workers={} median_s={:.3f} particle_steps_per_s={:.4g}\n",
               workers, median(tl), rl);
    fmt::print("| {} | {:.3g} | {:.3g} | {:.2f} | {:.3g} | {:.2f} |\n", workers, rs, rl, rs / rl, rr,
               rr / rl);
  }
  fs::remove_all(dir);
}
