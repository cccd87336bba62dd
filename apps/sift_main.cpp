// sift: the command line. It parses, dispatches to coupling/ and maps errors to exit codes:
// 0 success, 1 failed verification verdict, 2 bad input or usage, 3 a run that failed.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cstdio>
#include <string>
#include <vector>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/jobs.hpp"
#include "sift/error.hpp"
#include "sift/version.hpp"

namespace {

constexpr int exit_ok = 0;
constexpr int exit_usage = 2;
constexpr int exit_failed_run = 3;

struct CommonOptions {
  std::string case_path;
  std::string output;
  std::vector<std::string> sets;
  bool force = false;
  bool quiet = false;
};

void add_case_options(CLI::App* cmd, CommonOptions& o, bool with_output) {
  cmd->add_option("CASE", o.case_path, "case file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--set", o.sets, "override a case key: --set dotted.key=value (repeatable)");
  if (with_output) {
    cmd->add_option("-o,--output", o.output, "run file to write (default: CASE name + .h5)");
    cmd->add_flag("--force", o.force, "overwrite an existing output");
  }
  cmd->add_flag("-q,--quiet", o.quiet, "no progress output");
}

std::string default_output(const std::string& case_path, const std::string& suffix) {
  std::string stem = case_path;
  if (auto slash = stem.rfind('/'); slash != std::string::npos) stem = stem.substr(slash + 1);
  if (auto dot = stem.rfind('.'); dot != std::string::npos) stem = stem.substr(0, dot);
  return stem + suffix;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sift;
  CLI::App app{"sift: verify continuum segregation models against particle simulations"};
  app.set_version_flag("--version", std::string(sift::version) + " (" + sift::git_commit + ")");
  app.require_subcommand(1);

  CommonOptions run_o, pde_o, check_o;
  int threads = 0;
  bool resume = false;
  std::string report_dir;
  auto* run = app.add_subcommand("run", "the whole case: DEM, coarse-graining, fits, PDE, verdict");
  add_case_options(run, run_o, true);
  run->add_option("--threads", threads, "OpenMP threads (overrides dem.threads)")
      ->check(CLI::Range(1, 256));
  run->add_flag("--resume", resume, "continue an interrupted run from its checkpoint");
  run->add_option("--report", report_dir, "report folder (default: OUTPUT name + _report)");

  auto* pde = app.add_subcommand("pde", "only the [pde] part, with exact-solution errors");
  add_case_options(pde, pde_o, true);

  bool list_keys = false;
  auto* check = app.add_subcommand("check", "validate a case, print the resolved parameters");
  check->add_option("CASE", check_o.case_path, "case file (TOML)")->check(CLI::ExistingFile);
  check->add_option("--set", check_o.sets, "override a case key: --set dotted.key=value");
  check->add_flag("--keys", list_keys, "print the reference of every case key (Markdown)");

  std::string cg_input;
  CommonOptions cg_o;
  auto* cg = app.add_subcommand("cg", "coarse-grain stored frames again");
  cg->add_option("RUN", cg_input, "run file with frames")->required()->check(CLI::ExistingFile);
  cg->add_option("--set", cg_o.sets, "override a cg key: --set cg.key=value");
  cg->add_option("-o,--output", cg_o.output, "run file to write (default: RUN name + _cg.h5)");
  cg->add_flag("--force", cg_o.force, "overwrite an existing output");
  cg->add_flag("-q,--quiet", cg_o.quiet, "no progress output");

  std::string sweep_path;
  auto* sweep = app.add_subcommand("sweep", "a parameter study (spreads over MPI ranks)");
  sweep->add_option("SWEEP", sweep_path, "sweep file (TOML)")->required()->check(CLI::ExistingFile);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? exit_ok : exit_usage;
  }

  try {
    if (*check) {
      if (list_keys) {
        fmt::print("{}", coupling::case_reference_markdown());
        return exit_ok;
      }
      if (check_o.case_path.empty()) {
        fmt::print(stderr, "sift check: a CASE file is required (or --keys)\n");
        return exit_usage;
      }
      const auto c = coupling::read_case(check_o.case_path, check_o.sets);
      fmt::print("# {}: valid\n{}\n{}", check_o.case_path, coupling::case_summary(c),
                 coupling::format_case(c));
      return exit_ok;
    }
    if (*pde) {
      const auto c = coupling::read_case(pde_o.case_path, pde_o.sets);
      coupling::JobOptions jo;
      jo.output = pde_o.output.empty() ? default_output(pde_o.case_path, "_pde.h5") : pde_o.output;
      jo.force = pde_o.force;
      jo.quiet = pde_o.quiet;
      return coupling::run_pde_job(c, jo);
    }
    if (*run) {
      std::vector<std::string> sets = run_o.sets;
      if (threads > 0) sets.push_back(fmt::format("dem.threads={}", threads));
      const auto c = coupling::read_case(run_o.case_path, sets);
      coupling::JobOptions jo;
      jo.output = run_o.output.empty() ? default_output(run_o.case_path, ".h5") : run_o.output;
      jo.force = run_o.force;
      jo.quiet = run_o.quiet;
      jo.resume = resume;
      jo.report_dir = report_dir;
      return coupling::run_case_job(c, jo);
    }
    if (*cg) {
      coupling::JobOptions jo;
      jo.output = cg_o.output.empty() ? default_output(cg_input, "_cg.h5") : cg_o.output;
      jo.force = cg_o.force;
      jo.quiet = cg_o.quiet;
      return coupling::run_cg_job(cg_input, cg_o.sets, jo);
    }
    if (*sweep) return coupling::run_sweep_job(sweep_path, argc, argv);
  } catch (const ConfigError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_usage;
  } catch (const IoError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_usage;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_failed_run;
  }
  return exit_usage;
}
