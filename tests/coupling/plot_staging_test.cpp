// The report's plots are staged: a plotting script that fails half-way (a full disk, a missing
// module) leaves the folder's plots as they were, and one that succeeds replaces them whole,
// removing the plots an earlier run made that this one did not (a reused report folder never
// mixes two runs' figures). The scripts here are tiny Python stand-ins for plot_report.py.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "sift/coupling/io/plot_script.hpp"
#include "sift/coupling/pipeline/run_output.hpp"

namespace fs = std::filesystem;
using sift::coupling::run_plot_script_at;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A script that writes each (name, text) into the folder it is given, then exits with `status`.
fs::path script(const fs::path& dir, const std::string& name,
                const std::vector<std::pair<std::string, std::string>>& files, int status) {
  const fs::path p = dir / name;
  std::ofstream s(p);
  s << "import os, sys\nout = sys.argv[-1]\n";
  for (const auto& [file, text] : files)
    s << "open(os.path.join(out, '" << file << "'), 'w').write('" << text << "')\n";
  if (status != 0) s << "print('disk full', file=sys.stderr)\nsys.exit(" << status << ")\n";
  return p;
}

bool only_plots_left(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().starts_with(".plots.partial")) return false;
  return true;
}

// An empty scratch folder with a report folder inside: prefix + this process's id.
fs::path fresh_scratch(const std::string& prefix) {
  const fs::path scratch = fs::temp_directory_path() / (prefix + std::to_string(::getpid()));
  fs::remove_all(scratch);
  fs::create_directories(scratch / "report");
  return scratch;
}

}  // namespace

TEST_CASE("plots: a failed script leaves the old plots, a good one replaces them whole",
          "[plots]") {
  if (!fs::exists("/usr/bin/python3")) {
    WARN("no /usr/bin/python3: the staging is not exercised here");
    return;
  }
  const fs::path scratch = fresh_scratch("sift_plot_staging_");
  const fs::path report = scratch / "report";
  std::ofstream(report / "summary.md") << "the run's table\n";  // not a plot: never touched

  // First run: two plots.
  REQUIRE(run_plot_script_at(
      script(scratch, "first.py", {{"a.png", "run 1 a"}, {"b.png", "run 1 b"}}, 0).string(),
      {report.string()}, report.string(), true));
  CHECK(slurp(report / "a.png") == "run 1 a");
  CHECK(slurp(report / "b.png") == "run 1 b");
  CHECK(only_plots_left(report));

  // A script that writes one plot, then fails: nothing of it reaches the folder.
  CHECK_FALSE(run_plot_script_at(
      script(scratch, "fails.py", {{"a.png", "truncat"}}, 1).string(), {report.string()},
      report.string(), true));
  CHECK(slurp(report / "a.png") == "run 1 a");
  CHECK(slurp(report / "b.png") == "run 1 b");
  CHECK(only_plots_left(report));

  // A later run that makes only a.png: b.png, an earlier run's figure, goes; summary.md stays.
  REQUIRE(run_plot_script_at(script(scratch, "second.py", {{"a.png", "run 2 a"}}, 0).string(),
                             {"--title", "x", report.string()}, report.string(), true));
  CHECK(slurp(report / "a.png") == "run 2 a");
  CHECK_FALSE(fs::exists(report / "b.png"));
  CHECK(slurp(report / "summary.md") == "the run's table\n");
  CHECK(only_plots_left(report));
  fs::remove_all(scratch);
}

// A new report in a reused folder: when its plots fail (here plot_report.py on a run file that
// is not there) or are not asked for, the last run's plots go, so that the new summary.md never
// sits beside another run's figures.
TEST_CASE("plots: a new report without plots of its own removes the last run's", "[plots]") {
  if (!fs::exists("/usr/bin/python3")) {
    WARN("no /usr/bin/python3: the staging is not exercised here");
    return;
  }
  const fs::path scratch = fresh_scratch("sift_plot_reuse_");
  const fs::path report = scratch / "report";
  std::ofstream(report / "notes.txt") << "the user's own file\n";  // not listed: never touched
  for (const bool plots : {true, false}) {
    REQUIRE(run_plot_script_at(script(scratch, "old.py", {{"B.png", "last run"}}, 0).string(),
                               {report.string()}, report.string(), true));
    REQUIRE(fs::exists(report / "B.png"));
    sift::coupling::write_report(report.string(), "this run's table\n",
                                 (scratch / "missing.h5").string(), true, plots);
    INFO("plots asked: " << plots);
    CHECK(slurp(report / "summary.md") == "this run's table\n");
    CHECK_FALSE(fs::exists(report / "B.png"));
    CHECK_FALSE(fs::exists(report / ".sift-plots"));
    CHECK(slurp(report / "notes.txt") == "the user's own file\n");
  }
  fs::remove_all(scratch);
}
