#include "sift/coupling/sweep/run_point.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "sift/coupling/io/checkpoint.hpp"
#include "sift/coupling/workflows/run_case.hpp"
#include "sift/error.hpp"

namespace sift::coupling::sweep {

namespace fs = std::filesystem;

std::string run_file_of(const std::string& out_dir, const Point& p) {
  return (fs::path(out_dir) / (p.name + ".h5")).string();
}

RunOutcome run_point(const Point& p, const std::string& out_dir, int rank, bool reports) {
  RunOutcome o;
  o.index = p.index;
  o.rank = rank;
  const std::string out = run_file_of(out_dir, p);
  if (fs::exists(out)) {
    o.status = RunStatus::skipped;
    return o;
  }
  RunCaseOptions ro;
  ro.output = out;
  ro.quiet = true;
  ro.plots = reports;
  ro.report_dir = (fs::path(out_dir) / (p.name + "_report")).string();
  // An earlier attempt that got as far as a checkpoint continues from it; one that did not
  // starts again (force: its half-written .partial is replaced).
  ro.resume = fs::exists(checkpoint_path(out)) && fs::exists(out + ".partial");
  ro.force = true;
  ro.start_over = fmt::format("start this run over by removing {} and {} (sift sweep has no --force)",
                              checkpoint_path(out), out + ".partial");
  ro.how_to_continue = "start the sweep again to continue";
  o.resumed = ro.resume;
  const std::string log_path = (fs::path(out_dir) / (p.name + ".log")).string();
  std::FILE* log = std::fopen(log_path.c_str(), "a");
  const auto start = std::chrono::steady_clock::now();
  try {
    const CaseResult run = run_case(p.resolved, ro);
    fmt::print(log ? log : stdout, "{}", run.summary);
    o.exit_code = run.pass ? 0 : 1;
    o.status = RunStatus::done;
  } catch (const Interrupted& e) {
    o.status = RunStatus::interrupted;
    o.message = e.what();
  } catch (const std::exception& e) {
    o.status = RunStatus::failed;
    o.message = e.what();
  }
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (log) {
    if (!o.message.empty()) fmt::print(log, "{}: {}\n", status_name(o.status), o.message);
    std::fclose(log);
  }
  return o;
}

}  // namespace sift::coupling::sweep
