#include "sift/coupling/workflows/run_sweep.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <exception>
#include <optional>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/io/output_lock.hpp"
#include "sift/coupling/io/plot_script.hpp"
#include "sift/coupling/io/run_file.hpp"
#include "sift/coupling/io/text_file.hpp"
#include "sift/coupling/case/case_summary.hpp"
#include "sift/coupling/sweep/dispatch.hpp"
#include "sift/coupling/sweep/run_point.hpp"
#include "sift/coupling/sweep/sweep_plan.hpp"
#include "sift/coupling/sweep/sweep_summary.hpp"
#include "sift/error.hpp"
#include "sift/h5/h5.hpp"
#include "sift/progress.hpp"

namespace sift::coupling {

namespace {

namespace fs = std::filesystem;
using namespace sweep;

// study.toml and study.sweep.toml both -> study_sweep/
std::string default_dir(const std::string& sweep_file) {
  std::string stem = fs::path(sweep_file).stem().string();
  if (stem.size() > 6 && stem.ends_with(".sweep")) stem.resize(stem.size() - 6);
  return stem + "_sweep";
}

// A complete run file left by an earlier start must be of the same case (threads aside), or the
// sweep file (or its base case) changed since: refuse rather than mix two studies in one summary.
void check_existing(const Plan& plan, const std::string& dir) {
  for (const auto& p : plan.points) {
    const std::string file = run_file_of(dir, p);
    if (!fs::exists(file)) continue;
    const RunFileCase made = run_file_case(file, p.resolved);
    if (made == RunFileCase::analysis_without_pde_keys)
      throw ConfigError(plan.sweep_file, 0, "", "",
                        fmt::format("{} is run {} of this sweep, made by an older sift whose "
                                    "analysis ignored the [pde] keys that the run gives (q, "
                                    "diffusivity, depth, their files, [pde.initial]): its DEM is "
                                    "this run's, its verdict is not",
                                    file, p.name),
                        "remove it, and the sweep runs that point again; or another output "
                        "folder (-o)");
    if (made == RunFileCase::other)
      throw ConfigError(plan.sweep_file, 0, "", "",
                        fmt::format("{} exists but was made from another case than run {} of this "
                                    "sweep", file, p.name),
                        "remove it, or give the sweep another output folder (-o)");
  }
}

// `--dry-run`: the runs, what each costs, and what the whole study costs on R ranks.
SweepResult planned(const Plan& plan, const std::string& dir) {
  double total = 0, longest = 0;
  SweepResult r;
  r.status = SweepResult::Status::planned;
  r.runs = plan.points.size();
  std::string& out = r.text;
  out += fmt::format("# sweep {}: {} runs of {}, {} thread(s) each, into {}/\n", plan.sweep_file,
                     plan.points.size(), plan.base, plan.threads_per_rank, dir);
  for (const auto& p : plan.points) {
    const double s = estimated_dem_work(p.resolved, this_host()).seconds;
    total += s;
    longest = std::max(longest, s);
    const bool complete = fs::exists(run_file_of(dir, p));
    r.complete += complete;
    out += fmt::format("{:<40} ~{:>9.0f} s{}\n", p.name, s, complete ? "  (complete)" : "");
  }
  out += fmt::format("# total ~{:.3g} h of DEM; with dynamic hand-out, R ranks take about "
                     "max(total / R, longest run = {:.3g} h):\n",
                     total / 3600, longest / 3600);
  for (int ranks : {1, 2, 4, 8, 16, 32, 64})
    if (ranks <= static_cast<int>(plan.points.size()))
      out += fmt::format("#   {:>3} ranks ({:>4} cores): ~{:.3g} h\n", ranks,
                         ranks * plan.threads_per_rank, std::max(total / ranks, longest) / 3600);
  return r;
}

}  // namespace

SweepResult run_sweep(const std::string& sweep_file, const SweepOptions& o) {
  const std::string dir = o.output_dir.empty() ? default_dir(sweep_file) : o.output_dir;
  if (o.dry_run) return planned(read_plan(sweep_file, o.threads), dir);
  // The output folder and the summary's paths, checked before any run starts.
  check_output_dir(dir, o.output_dir.empty() ? "the sweep's output folder" : "-o");
  if (fs::is_directory(dir)) {
    for (const char* name : {"summary.h5", "summary.md"})
      check_output_file((fs::path(dir) / name).string(), "the sweep summary");
    check_output_dir((fs::path(dir) / "plots").string(), "the sweep's plots folder");
  }
  std::optional<Summary> summary;
  Plan plan;
  bool interrupted = false;
  // One sweep per folder: a second one started beside it overwrote the runs' logs and summary
  // entries with "failed" (each of its runs found the other's lock). Rank 0 holds DIR/sweep.lock
  // to the end; the ranks of one sweep share the folder.
  std::optional<OutputLock> folder_lock;
  {
    MpiSession mpi(nullptr, nullptr);
    const bool root = mpi.rank() == 0;
    // Every rank reads the plan (it is cheap and deterministic); only rank 0 reports problems.
    int ok = 1;
    std::exception_ptr error;
    try {
      plan = read_plan(sweep_file, o.threads);
      // A LAMMPS run starts its own MPI launcher, which fails inside an MPI rank (every run
      // failed in MPI_Init, and the sweep then hung).
      if (mpi.size() > 1)
        for (const auto& p : plan.points)
          if (p.resolved.engine == DemEngine::lammps)
            throw ConfigError(sweep_file, 0, "dem.engine", "\"lammps\"",
                              fmt::format("run {} uses LAMMPS, whose own MPI launcher cannot start "
                                          "inside the sweep's {} MPI ranks",
                                          p.name, mpi.size()),
                              "a sweep of LAMMPS runs without mpirun (one run after another), "
                              "or dem.engine = \"sift\" under mpirun");
      if (root) {
        fs::create_directories(dir);
        folder_lock.emplace((fs::path(dir) / "sweep").string());
        check_existing(plan, dir);
        // An earlier sweep's summary would sit beside runs it does not describe until this one
        // ends (or for good, if it is interrupted): gone now, written again at the end.
        for (const char* old : {"summary.md", "summary.h5"}) {
          std::error_code ec;
          fs::remove(fs::path(dir) / old, ec);
        }
      }
    } catch (const ConfigError&) {
      ok = 0;
      error = std::current_exception();
    } catch (const IoError&) {
      ok = 0;
      error = std::current_exception();
    }
    if (!mpi.broadcast(root ? ok : 1) || !ok) {
      if (root && error) std::rethrow_exception(error);
      SweepResult r;
      r.status = SweepResult::Status::refused;
      return r;
    }

    std::size_t complete = 0;
    for (const auto& p : plan.points) complete += fs::exists(run_file_of(dir, p));
    if (root && !o.quiet)
      fmt::print(stderr, "sweep: {} runs ({} already complete) on {} rank(s) x {} thread(s), into {}/\n",
                 plan.points.size(), complete, mpi.size(), plan.threads_per_rank, dir);
    Progress progress(Progress::detect_style(o.quiet || !root));
    progress.begin("sweep", 0, static_cast<double>(plan.points.size()), " runs");
    std::size_t finished = 0;
    const auto outcomes = dispatch(
        mpi, plan.points.size(),
        [&](std::size_t k) { return run_point(plan.points[k], dir, mpi.rank(), o.reports); },
        [&](const RunOutcome& r) {
          progress.update(static_cast<double>(++finished));
          if (r.status == RunStatus::failed && !o.quiet)
            fmt::print(stderr, "\nsweep: run {} failed: {}\n", plan.points[r.index].name, r.message);
          if (r.status == RunStatus::interrupted) interrupted = true;
        });
    progress.finish();
    SweepResult r;
    r.runs = plan.points.size();
    if (!root) {
      r.status = SweepResult::Status::helper_rank;
      return r;
    }
    if (interrupted) {
      r.status = SweepResult::Status::interrupted;
      r.complete = static_cast<std::size_t>(
          std::count_if(plan.points.begin(), plan.points.end(),
                        [&](const Point& p) { return fs::exists(run_file_of(dir, p)); }));
      return r;
    }
    summary = summarise(plan, dir, outcomes);
  }
  // After MPI_Finalize: the summary plots fork a Python process.
  const std::string h5_path = (fs::path(dir) / "summary.h5").string();
  write_summary_h5(h5_path, plan, *summary);
  const std::string table = summary_table(plan, *summary);
  write_text_file((fs::path(dir) / "summary.md").string(), table);
  run_plot_script("plot_sweep.py", {h5_path, (fs::path(dir) / "plots").string()},
                  (fs::path(dir) / "plots").string(), o.quiet);
  SweepResult r;
  r.status = SweepResult::Status::summarised;
  r.text = table;
  r.summary_h5 = h5_path;
  r.runs = plan.points.size();
  r.complete = static_cast<std::size_t>(summary->done + summary->skipped);
  r.failed = static_cast<std::size_t>(summary->failed);
  r.verdict_failed = static_cast<std::size_t>(summary->verdict_fail);
  return r;
}

}  // namespace sift::coupling
