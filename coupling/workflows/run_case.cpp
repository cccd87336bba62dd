// `sift run`'s work. Checkpoints are written every checkpoint_interval wall seconds, on
// SIGINT/SIGTERM and at the end; `--resume` continues from them bitwise.
#include "sift/coupling/workflows/run_case.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <optional>
#include <limits>
#include <string_view>
#include <vector>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/case/case_schema.hpp"
#include "sift/coupling/io/cg_output.hpp"
#include "sift/coupling/io/checkpoint.hpp"
#include "sift/coupling/io/frames_writer.hpp"
#include "sift/coupling/case/profile_file.hpp"
#include "sift/coupling/io/output_lock.hpp"
#include "sift/coupling/io/run_file.hpp"
#include "sift/coupling/lammps/lammps_dem.hpp"
#include "sift/version.hpp"
#include "sift/coupling/io/pde_output.hpp"
#include "sift/coupling/pipeline/analysis.hpp"
#include "sift/coupling/pipeline/engine_frame.hpp"
#include "sift/coupling/pipeline/overlap_record.hpp"
#include "sift/coupling/pipeline/run_output.hpp"
#include "sift/error.hpp"
#include "sift/dem/gravity.hpp"
#include "sift/progress.hpp"

namespace sift::coupling {

namespace {

std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) { g_signal = sig; }

// Installs SIGINT/SIGTERM handlers for the lifetime of the DEM loop, restoring the old ones.
class SignalGuard {
 public:
  SignalGuard() {
    g_signal = 0;
    old_int_ = std::signal(SIGINT, on_signal);
    old_term_ = std::signal(SIGTERM, on_signal);
  }
  ~SignalGuard() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }
  int signal() const { return g_signal; }

 private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};

struct LoopState {
  long next_frame = 0;
  OverlapRecord overlap;  // largest overlap per interval, for /dem and the summary
  // The DEM's wall time: this process's since `started` (set when the DEM starts), plus that of
  // the segments before a resume (sift's engine: from the checkpoint; NaN for checkpoints that
  // did not record it). A resumed LAMMPS run counts from the resume.
  std::chrono::steady_clock::time_point started;
  double wall_before = 0.0;
  double wall() const {
    return wall_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
};

void save(const std::string& path, const Case& c, const dem::Engine& engine,
          const cg::CgAccumulator& acc, const LoopState& loop, const std::string& run_id) {
  write_checkpoint(path, engine.save_state(), format_case(c), [&](const h5::Group& root) {
    root.set_attr("run_id", run_id);
    acc.save(root.require_group("cg_accumulator"));
    root.set_attr("next_frame", static_cast<std::int64_t>(loop.next_frame));
    // The engine's running peak of the interval in progress is not part of dem::State (a
    // restore clears it): folded into that interval's entry, or a resumed run would lose the
    // steps of the interval before the checkpoint.
    std::vector<double> peak = loop.overlap.peak;
    if (!peak.empty()) {
      double& p = peak[loop.overlap.bin(engine.time())];
      p = std::max(p, engine.peak_overlap());
    }
    root.write("peak_overlap", peak);
    root.set_attr("dem_wall_s", loop.wall());
  });
}

// The time unit of messages: seconds in an SI case.
std::string time_unit(const Case& c) { return c.units.si ? " s" : ""; }

SimulationError in_case_units(const SimulationError& e, const Case& c, const std::string& prefix = "") {
  return e.in_units(c.units.to_user(1.0, Dim::time), time_unit(c), prefix);
}

// Settles the loose packing before t = 0 (Engine::settle), with a progress line.
dem::SettleResult settle(dem::Engine& engine, const Case& c, bool quiet) {
  Progress progress(Progress::detect_style(quiet));
  progress.begin("settle", 0.0, c.units.to_user(c.dem.settle_max_time, Dim::time), "",
                 time_unit(c));
  dem::SettleOptions so;
  so.max_speed = c.dem.settle_speed;
  so.max_time = c.dem.settle_max_time;
  try {
    const dem::SettleResult r = engine.settle(so);
    progress.update(c.units.to_user(r.time, Dim::time));
    progress.stop(r.converged ? "at rest" : "not at rest (dem.settle_max_time reached)");
    return r;
  } catch (const SimulationError& e) {
    throw in_case_units(e, c, "while settling before t = 0: ");
  }
}

// The checkpoint's case must be this case: a resumed run with other parameters would be neither.
// Thread counts are no parameters: a run continued on more or fewer cores (a session on a busier
// machine) is the same run, as one started on them would be.
// The texts are compared as comparable_case_text makes them (no threads, no comments, no
// [limits]); the stored text is not read as a case again, which would resolve its file paths
// from the checkpoint's folder.
// Keys that format_case writes since a later version: a checkpoint's case without the key's line
// was made before it existed, that is with the behaviour of `before`. Such a line of the present
// case is dropped for the comparison when it holds that value; any other value is a change (the
// refusal names it). dem.lever_arm (2026-12-17): "contact" on sift's engine, "lammps" on LAMMPS
// (its own), the defaults. dem.adaptive_skin (2026-12-18): false, which is not the default: an
// older checkpoint resumes with --set dem.adaptive_skin=false.
std::string without_keys_added_since(const std::string& stored_case, const std::string& now,
                                     const Case& c) {
  const std::string lever =
      c.engine == DemEngine::lammps ? "lever_arm = \"lammps\"\n" : "lever_arm = \"contact\"\n";
  const std::vector<std::pair<std::string, std::string>> added = {
      {"\nlever_arm = ", lever}, {"\nadaptive_skin = ", "adaptive_skin = false\n"}};
  std::vector<std::string> before;
  for (const auto& [key, line] : added)
    if (stored_case.find(key) == std::string::npos) before.push_back(line);
  return without_case_lines(now, [&](std::string_view, std::string_view line) {
    return std::find(before.begin(), before.end(), line) != before.end();
  });
}

// Lines that format_case wrote before a later version and writes no more: the keys whose
// default depends on the subcommand (KeySpec::default_by_subcommand; pde.cells, 2026-12-17)
// were written with their default whether given or not, so a present case that does not give
// one matches a stored line holding its default (their names are unique among format_case's
// keys). An old run that gave pde.cells = 200 itself resumes as if it had not: its PDE then
// uses 100 cells.
std::string without_keys_dropped_since(const std::string& stored_case, const Case& c) {
  std::vector<std::string> dropped;
  const Case defaults;
  for (const KeySpec& spec : case_schema())
    if (spec.default_by_subcommand && !c.is_given(spec.key))
      dropped.push_back(fmt::format("{} = {}\n", spec.key.substr(spec.key.rfind('.') + 1),
                                    spec.get(defaults)));
  return without_case_lines(stored_case, [&](std::string_view, std::string_view line) {
    return std::find(dropped.begin(), dropped.end(), line) != dropped.end();
  });
}

void refuse_changed_case(const std::string& stored_text, const Case& c, const std::string& ckpt,
                         const std::string& start_over) {
  const std::string stored_case = without_keys_dropped_since(upgraded_case_text(stored_text), c);
  std::string now = without_keys_added_since(stored_case, format_case(c), c);
  // A checkpoint from before sift run honoured [pde]'s q, D, depth and initial state: those keys
  // never touch the DEM, so whatever the present case gives of them (which its analysis now
  // honours) changes nothing of the run that resumes.
  if (!stored_text.starts_with(case_text_marker)) now = without_run_ignored_pde_keys(now);
  if (comparable_case_text(stored_case) != comparable_case_text(now)) {
    const std::string changes =
        case_changes(comparable_case_text(stored_case), comparable_case_text(now));
    const bool before_adaptive_skin =
        stored_case.find("\nadaptive_skin = ") == std::string::npos && c.dem.adaptive_skin;
    throw ConfigError(c.path, 0, "", "",
                      fmt::format("the case differs from the one the checkpoint {} was made "
                                  "with: {}",
                                  ckpt, changes.empty() ? "(formatting only)" : changes),
                      std::string(before_adaptive_skin
                                      ? "the checkpoint is from before the adaptive skin: "
                                        "resume with --set dem.adaptive_skin=false; else "
                                      : "") +
                          "resume with the same case and --set values, or " + start_over);
  }
}

// What a resume may continue, for both engines, before anything of the checkpoint is restored:
// the .partial's frames and the checkpoint's state must be one run's, and that run this case's.
// Their run ids must match (files from before run ids: their cases must), or the data of two runs
// would end up in one complete-looking file (-o X and -o X.h5 share X.ckpt.h5, and --force on
// either replaces it). The case comes before the accumulators are read, so that another case's
// checkpoint is refused naming the keys that differ, not by an accumulator shape they change.
void refuse_foreign_checkpoint(const RunFile& out, const std::string& ckpt, const Case& c,
                               const std::string& start_over) {
  std::string ckpt_case, ckpt_id;
  read_checkpoint_file(ckpt, &ckpt_case, [&](const h5::Group& root) {
    if (root.has_attr("run_id")) ckpt_id = root.attr_string("run_id");
  }, start_over);
  const std::string file_id = out.run_id();
  const h5::Group r = out.root();
  const std::string file_case = r.has_attr("case_toml") ? r.attr_string("case_toml") : "";
  const bool same =
      !ckpt_id.empty() && !file_id.empty()
          ? ckpt_id == file_id
          : comparable_case_text(upgraded_case_text(file_case)) ==
                comparable_case_text(upgraded_case_text(ckpt_case));
  if (!same)
    throw IoError(out.partial_path(), "",
                  fmt::format("is not the run that checkpoint {} continues ({}): another run of "
                              "the same name replaced the checkpoint (-o NAME and -o NAME.h5 "
                              "share it); {}",
                              ckpt,
                              ckpt_id.empty() || file_id.empty()
                                  ? std::string("their cases differ")
                                  : fmt::format("run ids {} and {}", file_id, ckpt_id),
                              start_over));
  refuse_changed_case(ckpt_case, c, ckpt, start_over);
}

DemRecord record_of(const dem::Engine& engine, const Case& c) {
  DemRecord r;
  r.engine = "sift";
  r.engine_version = fmt::format("sift {} ({})", version, git_commit);
  r.n_flow = engine.n_flow();
  r.n_base = engine.n_base();
  r.steps = engine.step_count();
  r.dt = engine.dt();
  r.gravity = engine.gravity();
  r.workers = c.dem.threads;
  r.rebuilds = engine.rebuild_count();
  return r;
}

// sift's own engine, with on-the-fly coarse-graining, stored frames and checkpoints.
DemRecord run_sift_dem(const Case& c, const RunCaseOptions& o, RunFile& out, cg::CgAccumulator& acc,
                       LoopState& loop) {
  const std::string ckpt = checkpoint_path(o.output);
  const h5::Group root = out.root();
  dem::Engine engine(c.dem);
  engine.set_record_contacts(true);
  if (o.resume) {
    const dem::State s = read_checkpoint(ckpt, nullptr, [&](const h5::Group& g) {
      acc.restore(g.open_group("cg_accumulator"));
      loop.next_frame = g.attr_int64("next_frame");
      if (g.exists("peak_overlap")) loop.overlap.peak = g.read_double("peak_overlap");
      loop.wall_before = g.has_attr("dem_wall_s") ? g.attr_double("dem_wall_s")
                                                  : std::numeric_limits<double>::quiet_NaN();
    }, o.start_over);
    engine.restore_state(s);
    // Another thread count adds the forces in another order: the continuation is another
    // realisation of the same flow, not the run the checkpoint's segment was part of. Allowed
    // (the case is the same), but said, and recorded beside /dem@threads.
    if (s.threads != c.dem.threads) {
      if (!o.quiet)
        fmt::print(stderr, "note: resuming a checkpoint made on {} thread(s) on {}: from here the "
                           "trajectory is another realisation, not bitwise the uninterrupted "
                           "run's (/dem@threads_before_resume)\n",
                   s.threads, c.dem.threads);
      root.require_group("dem").set_attr("threads_before_resume", std::int64_t{s.threads});
    }
  } else {
    if (c.dem.settle_speed > 0) loop.overlap.settle = settle(engine, c, o.quiet);
  }
  // Steps counted in the rate: all of them when the wall time of earlier segments is known.
  const long long first_step = std::isnan(loop.wall_before) ? engine.step_count() : 0;
  if (std::isnan(loop.wall_before)) loop.wall_before = 0.0;
  write_dem_attributes(root, c, record_of(engine, c));
  if (loop.overlap.settle) write_settle_attributes(root, c, *loop.overlap.settle);
  out.flush();

  Progress progress(Progress::detect_style(o.quiet));
  const double t_end = c.dem.t_end;
  const double dt = engine.dt();
  progress.begin("dem", c.units.to_user(engine.time(), Dim::time), c.units.to_user(t_end, Dim::time),
                 "", time_unit(c));
  using clock = std::chrono::steady_clock;
  auto last_checkpoint = clock::now();
  // The host loop wakes at the steps that need it: a CG sample, a frame, the last step of an
  // overlap interval, every tick-th step (progress; signals and checkpoints at least) and the end; the
  // steps between run in one engine call, so 2 threads share one OpenMP region across them.
  constexpr long long tick = 256;
  const auto t_of = [dt](long long step) { return static_cast<double>(step) * dt; };
  const auto frame_due = [&](double t) {
    return c.output.frames_interval > 0 &&
           t >= loop.next_frame * c.output.frames_interval - 0.5 * dt;
  };
  const auto needs_host = [&](long long step) {
    const double t = t_of(step);
    return step % tick == 0 || t >= t_end - 0.5 * dt || acc.wants(t) || frame_due(t) ||
           loop.overlap.bin(t) != loop.overlap.bin(t_of(step + 1));
  };
  try {
    SignalGuard signals;
    cg::Frame sample;  // reused: a warm cg::Frame allocates nothing
    // The starting state is the sample and the frame due at t = 0 (its forces are recorded at
    // construction), so that both sit on their lattices k * interval from k = 0, as LAMMPS's
    // dumps do.
    auto sample_and_store = [&](double t) {
      if (acc.wants(t)) {
        engine_frame(engine, sample);
        acc.add(sample);
      }
      if (frame_due(t)) {
        const cg::Frame f = engine_frame(engine, c.output.contacts);
        write_frame(root, loop.next_frame, f, engine.angular_velocities(), c.output.contacts,
                    c.units.length(), c.units.time(), c.units.mass());
        ++loop.next_frame;
      }
    };
    if (!o.resume) sample_and_store(engine.time());
    while (engine.time() < t_end - 0.5 * dt) {
      long long n = 1;
      while (!needs_host(engine.step_count() + n)) ++n;
      if (n > 1) {
        engine.set_record_contacts(false);
        engine.advance(n - 1);
      }
      // Contacts are recorded only for the steps that list them (a CG sample, a stored frame
      // with contacts): on every step they would cost 30-40% of a step on the paper scenes
      // (bench/dem_vs_lammps, its recording column). t_next
      // is the engine's own time after the step, bit for bit.
      const double t_next = t_of(engine.step_count() + 1);
      engine.set_record_contacts(acc.wants(t_next) || (c.output.contacts && frame_due(t_next)));
      engine.step();
      const double t = engine.time();
      if (loop.overlap.bin(t) != loop.overlap.bin(t_of(engine.step_count() + 1)) ||
          t >= t_end - 0.5 * dt) {
        double& peak = loop.overlap.peak[loop.overlap.bin(t)];
        peak = std::max(peak, engine.peak_overlap());
        engine.reset_peak_overlap();
      }
      sample_and_store(t);
      // The signal and the checkpoint clock at every wake, not only every tick-th step: where
      // every step wakes the host (cg.sample_interval = dt) a tick can take minutes.
      if (engine.step_count() % tick == 0) progress.update(c.units.to_user(t, Dim::time));
      {
        const double since =
            std::chrono::duration<double>(clock::now() - last_checkpoint).count();
        if (signals.signal() || since >= c.output.checkpoint_interval) {
          out.flush();  // first: a checkpoint must never be ahead of the .partial
          save(ckpt, c, engine, acc, loop, out.run_id());
          last_checkpoint = clock::now();
          if (signals.signal()) {
            progress.stop("interrupted");
            throw Interrupted(c.units.to_user(t, Dim::time), engine.step_count(), -1,
                              fmt::format("interrupted by signal {}; checkpoint {} written, {}",
                                          signals.signal(), ckpt, o.how_to_continue),
                              time_unit(c));
          }
        }
      }
    }
  } catch (const Interrupted&) {
    throw;
  } catch (const SimulationError& e) {
    progress.stop("failed");
    throw in_case_units(e, c);
  }
  save(ckpt, c, engine, acc, loop, out.run_id());
  progress.finish();
  DemRecord rec = record_of(engine, c);
  rec.first_step = first_step;
  return rec;
}

}  // namespace

CaseResult run_case(const Case& c, const RunCaseOptions& o) {
  const std::string ckpt = checkpoint_path(o.output);
  // Every output path is checked before the DEM starts, not found wrong after it.
  check_output_file(o.output, "-o");
  check_output_not_input(o.output, case_input_files(c));
  for (const std::string& beside : {ckpt, ckpt + ".tmp", beside_run_file(o.output, ".xdmf")})
    check_output_not_input(beside, case_input_files(c));
  check_output_file(o.output + ".partial", "the partial file beside -o");
  check_output_file(o.output + ".lock", "the lock file beside -o");
  check_output_file(ckpt + ".tmp", "the checkpoint's temporary file");
  const std::string xdmf_path = beside_run_file(o.output, ".xdmf");
  if (c.output.frames_interval > 0) check_output_file(xdmf_path, "the XDMF file beside -o");
  const std::string report = o.report_dir.empty() ? report_dir_for(o.output) : o.report_dir;
  check_output_dir(report, o.report_dir.empty() ? "the report folder" : "--report");
  {
    // The report folder is made after the run file: one of the run's own files there would
    // fail only then.
    namespace fs = std::filesystem;
    std::error_code ec;
    const auto same = [&](const std::string& a, const std::string& b) {
      return fs::weakly_canonical(fs::absolute(a), ec) == fs::weakly_canonical(fs::absolute(b), ec);
    };
    for (const std::string& f : {o.output, o.output + ".partial", ckpt, xdmf_path})
      if (same(report, f))
        throw IoError(report, "", fmt::format("--report names {}, a file of this run; give "
                                              "another folder", f));
    // The report's summary.md and figures would replace the user's own files of those names
    // there (--report pointing at the case's folder overwrote a summary.md).
    for (const std::string& in : case_input_files(c))
      if (same(report, fs::path(fs::absolute(in)).parent_path().string()))
        throw IoError(report, "", fmt::format("--report names the folder of {}, an input of "
                                              "this run; give a folder of its own",
                                              in));
  }
  // Two runs with their own -o but one --report would mix their summaries and figures: the
  // folder is locked (beside it, as FOLDER.lock) for the whole run.
  std::optional<OutputLock> report_lock;
  if (!o.report_dir.empty()) {
    std::filesystem::path folder = std::filesystem::absolute(report).lexically_normal();
    if (folder.filename().empty()) folder = folder.parent_path();  // "rep/"
    std::error_code ec;
    std::filesystem::create_directories(folder.parent_path(), ec);
    report_lock.emplace(folder.string());
  }
  if (c.engine == DemEngine::lammps)
    check_output_dir(lammps::work_dir_for(o.output), "LAMMPS's work folder beside -o");
  // One writer per output: locked before anything of an earlier run is read or truncated. The
  // side files (checkpoint, report, XDMF, LAMMPS's work folder) are named after OUT without its
  // .h5, so `-o X.h5` and `-o X` share them: a second lock, on the checkpoint's name, keeps two
  // such runs apart.
  OutputLock lock(o.output);
  const OutputLock side_files_lock(ckpt);
  namespace fs = std::filesystem;
  const std::string partial = o.output + ".partial";
  if (o.resume && !fs::exists(ckpt))
    throw IoError(ckpt, "", "no checkpoint to resume from (run without --resume)");
  if (!o.resume && !o.force && !fs::exists(o.output) &&
      (fs::exists(partial) || fs::exists(ckpt))) {
    // Without a checkpoint (a run that failed or was killed before its first) there is nothing
    // to resume: only --force is advice that can be followed.
    if (!fs::exists(ckpt))
      throw IoError(o.output, "",
                    fmt::format("a failed or interrupted run of it left {} and no checkpoint to "
                                "continue from; start over with --force (which replaces it)",
                                partial));
    std::string left = fs::exists(partial) ? partial + " and " + ckpt : ckpt;
    throw IoError(o.output, "",
                  fmt::format("an interrupted run of it left {}; continue it with --resume, or "
                              "start over with --force (which replaces them)",
                              left));
  }
  RunFile out(o.output, o.force, o.resume, std::move(lock));
  if (!o.resume) {  // starting over: an old checkpoint must not be resumed into the new file
    std::error_code ec;
    fs::remove(ckpt, ec);
  }
  const h5::Group root = out.root();
  if (!o.resume) out.write_header(c);
  if (o.resume) refuse_foreign_checkpoint(out, ckpt, c, o.start_over);

  cg::CgAccumulator acc(c.cg);
  LoopState loop;
  loop.overlap.interval = c.cg.windows.length;
  loop.overlap.peak.resize(static_cast<std::size_t>(
                               std::max(1.0, std::ceil(c.dem.t_end / loop.overlap.interval - 1e-9))),
                           0.0);
  DemRecord rec;
  loop.started = std::chrono::steady_clock::now();
  if (c.engine == DemEngine::lammps) {
    lammps::RunOptions lo;
    lo.ranks = std::max(1, o.ranks);
    lo.quiet = o.quiet;
    lo.resume = o.resume;
    lo.work_dir = lammps::work_dir_for(o.output);
    lo.checkpoint = ckpt;
    lo.run_id = out.run_id();
    lo.how_to_continue = o.how_to_continue;
    SignalGuard signals;
    lo.stop = &g_signal;
    // On disk before LAMMPS runs (it never writes the .partial): a sift killed outright then
    // leaves a .partial that --resume can open beside the checkpoint, not a 96-byte stub.
    out.flush();
    rec = lammps::run_dem(c, lo, acc, loop.overlap);
    write_dem_attributes(root, c, rec);
  } else {
    rec = run_sift_dem(c, o, out, acc, loop);
  }
  {
    // The DEM's wall time with its on-the-fly coarse-graining, over every segment of a resumed
    // run (a checkpoint written before dem_wall_s was recorded: from the resume on), and its
    // rate over all particles.
    const double wall = loop.wall();
    const h5::Group g = root.require_group("dem");
    g.set_attr("wall_s", wall);
    g.set_attr("particle_steps_per_s", static_cast<double>(rec.n_flow + rec.n_base) *
                                           static_cast<double>(rec.steps - rec.first_step) / wall);
    // What the run really did: the neighbour list's builds set the cost of fast, soft flows
    // (the paper's soft scene rebuilds every 5-11 steps, a slow chute every 80-150).
    if (rec.rebuilds >= 0) g.set_attr("neighbor_rebuilds", static_cast<std::int64_t>(rec.rebuilds));
  }

  // After the DEM, SIGINT/SIGTERM no longer killed sift mid-analysis (exit 130/143 without a
  // word) or mid-report: they are held until the next step ends. Before the commit the run stays
  // .partial beside the checkpoint the DEM's end wrote, and --resume redoes the analysis; after
  // it the run file is complete and only the report is cut short.
  SignalGuard signals;
  auto stop_if_signalled = [&](const char* during) {
    if (!signals.signal()) return;
    throw Interrupted(c.units.to_user(c.dem.t_end, Dim::time), rec.steps, -1,
                      fmt::format("interrupted by signal {} during {}; the DEM is complete and "
                                  "its checkpoint {} written: {} (that redoes the analysis)",
                                  signals.signal(), during, ckpt, o.how_to_continue),
                      time_unit(c));
  };
  const auto& windows = acc.results();
  write_cg_group(root, c.cg, c.units, windows);
  out.flush();
  stop_if_signalled("the coarse-graining's output");
  Progress analysis_progress(Progress::detect_style(o.quiet));
  const Analysis a = analyse(c, windows, dem::gravity_normal(c.dem.angle_deg), &analysis_progress);
  stop_if_signalled("the analysis");
  write_fit_group(root, c, a);
  if (a.comparison) {
    write_pde_group(root, a.comparison->pde_params, c.units, a.comparison->pde_solution, std::nullopt);
  }
  write_compare_group(root, c, a);
  write_overlap_record(root, c, loop.overlap, windows);
  stop_if_signalled("the analysis's output");
  out.commit();
  const std::string summary =
      summary_markdown(c, a, rec, o.output) + overlap_summary(c, loop.overlap, windows);
  // From here the run file is complete: a write that fails (a full disk) fails the run (exit 3)
  // and says so, so that nobody redoes the DEM for a missing summary.md.
  try {
    if (c.output.frames_interval > 0) write_xdmf(xdmf_path, o.output);
    write_report(report, summary, o.output, o.quiet, o.plots && !signals.signal());
  } catch (const std::exception& e) {
    throw h5::WriteError(o.output, "",
                         fmt::format("complete (every result is in it), but the files beside "
                                     "it could not be written: {}",
                                     e.what()));
  }
  if (signals.signal())
    throw Interrupted(c.units.to_user(c.dem.t_end, Dim::time), rec.steps, -1,
                      fmt::format("interrupted by signal {} while the report was written: {} is "
                                  "complete, the report {} may lack its plots",
                                  signals.signal(), o.output, report),
                      time_unit(c));
  return CaseResult{summary,
                 a.state == FlowState::steady && (a.one_species || (a.comparison && a.comparison->pass))};
}

}  // namespace sift::coupling
