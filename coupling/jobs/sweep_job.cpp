// `sift sweep SWEEP.toml` (under `mpirun -n N` or alone): validate every run of the study, skip
// those already complete, spread the rest over the ranks, then summarise on rank 0.
#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/io/output_lock.hpp"
#include "sift/coupling/io/plot_script.hpp"
#include "sift/coupling/io/run_file.hpp"
#include "sift/coupling/jobs.hpp"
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
    if (fs::exists(file) && !made_from_case(file, p.resolved))
      throw ConfigError(plan.sweep_file, 0, "", "",
                        fmt::format("{} exists but was made from another case than run {} of this "
                                    "sweep", file, p.name),
                        "remove it, or give the sweep another output folder (-o)");
  }
}

// `--dry-run`: the runs, what each costs, and what the whole study costs on R ranks.
int print_plan(const Plan& plan, const std::string& dir, std::FILE* out) {
  double total = 0, longest = 0;
  fmt::print(out, "# sweep {}: {} runs of {}, {} thread(s) each, into {}/\n", plan.sweep_file,
             plan.points.size(), plan.base, plan.threads_per_rank, dir);
  for (const auto& p : plan.points) {
    const double s = estimated_dem_work(p.resolved).seconds;
    total += s;
    longest = std::max(longest, s);
    fmt::print(out, "{:<40} ~{:>9.0f} s{}\n", p.name, s,
               fs::exists(run_file_of(dir, p)) ? "  (complete)" : "");
  }
  fmt::print(out, "# total ~{:.3g} h of DEM; with dynamic hand-out, R ranks take about "
                  "max(total / R, longest run = {:.3g} h):\n",
             total / 3600, longest / 3600);
  for (int r : {1, 2, 4, 8, 16, 32, 64})
    if (r <= static_cast<int>(plan.points.size()))
      fmt::print(out, "#   {:>3} ranks ({:>4} cores): ~{:.3g} h\n", r, r * plan.threads_per_rank,
                 std::max(total / r, longest) / 3600);
  return 0;
}

}  // namespace

int run_sweep_job(const std::string& sweep_file, const SweepOptions& o) {
  const std::string dir = o.output_dir.empty() ? default_dir(sweep_file) : o.output_dir;
  if (o.dry_run) return print_plan(read_plan(sweep_file, o.threads), dir, o.out);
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
  {
    MpiSession mpi(nullptr, nullptr);
    const bool root = mpi.rank() == 0;
    // Every rank reads the plan (it is cheap and deterministic); only rank 0 reports problems.
    int ok = 1;
    std::optional<ConfigError> error;
    try {
      plan = read_plan(sweep_file, o.threads);
      if (root) {
        fs::create_directories(dir);
        check_existing(plan, dir);
      }
    } catch (const ConfigError& e) {
      ok = 0;
      error = e;
    }
    if (!mpi.broadcast(root ? ok : 1) || !ok) {
      if (root && error) throw *error;
      return 2;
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
    if (!root) return 0;
    if (interrupted) {
      fmt::print(stderr, "sweep: interrupted; {} of {} runs complete. Run the same command again to "
                         "resume (complete runs are skipped, unfinished ones continue from their "
                         "checkpoints).\n",
                 std::count_if(plan.points.begin(), plan.points.end(),
                               [&](const Point& p) { return fs::exists(run_file_of(dir, p)); }),
                 plan.points.size());
      return 3;
    }
    summary = summarise(plan, dir, outcomes);
  }
  // After MPI_Finalize: the summary plots fork a Python process.
  const std::string h5_path = (fs::path(dir) / "summary.h5").string();
  write_summary_h5(h5_path, plan, *summary);
  const std::string table = summary_table(plan, *summary);
  {
    std::ofstream md(fs::path(dir) / "summary.md");
    if (!md) throw IoError((fs::path(dir) / "summary.md").string(), "", "cannot write");
    md << table;
  }
  run_plot_script("plot_sweep.py", {h5_path, (fs::path(dir) / "plots").string()}, o.quiet);
  fmt::print(o.out, "{}\nsummary: {}\n", table, h5_path);
  // The last line says what the exit status means: under mpirun a non-zero status is followed by
  // the launcher's own banner, which reads like a crash (docs/sweep.md).
  const int status = summary->failed > 0 ? 3 : summary->verdict_fail > 0 ? 1 : 0;
  fmt::print(o.out, "sweep: {} runs, {} complete, {} failed, {} verdict(s) failed, exit {}\n",
             plan.points.size(), summary->done + summary->skipped, summary->failed,
             summary->verdict_fail, status);
  std::fflush(o.out);
  return status;
}

}  // namespace sift::coupling
