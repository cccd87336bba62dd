// sift: the command line. It parses, dispatches to the commands (commands/, each one workflow of
// coupling/ and its printing) and maps errors to exit codes: 0 success, 1 failed verification
// verdict, 2 bad input or usage, 3 a run that failed.
#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <omp.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "commands/exit_codes.hpp"
#include "sift/coupling/case/case_reader.hpp"
#include "sift/error.hpp"
#include "sift/version.hpp"

namespace {

using namespace sift::cli;

struct CommonOptions {
  std::string case_path;
  std::string output;
  std::vector<std::string> sets;
  bool force = false;
  bool quiet = false;
};

// -o "" would otherwise fall back to the default name, as if no -o had been given. A control
// character (a newline) is legal in a Linux name but breaks every log, table and message that
// names the output, one path per line.
const CLI::Validator output_path(
    [](std::string& s) {
      if (s.empty()) return std::string("an empty path");
      for (const char ch : s)
        if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f)
          return fmt::format("control character {} in the path '{}'",
                             sift::quote_for_message(std::string(1, ch)),
                             sift::quote_for_message(s));
      return std::string();
    },
    "PATH");

void add_case_options(CLI::App* cmd, CommonOptions& o, bool with_output) {
  cmd->add_option("CASE", o.case_path, "case file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--set", o.sets, "override a case key: --set dotted.key=value (repeatable)");
  if (with_output) {
    cmd->add_option("-o,--output", o.output, "run file to write (default: CASE name + .h5)")
        ->check(output_path);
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
  // The DEM's parallel regions need the team they ask for (fixed row ranges per thread): with
  // OMP_DYNAMIC=true the runtime may start fewer, and the run stopped with exit 3.
  omp_set_dynamic(0);
  CLI::App app{"sift: verify continuum segregation models against particle simulations"};
  app.set_version_flag("--version", std::string(sift::version) + " (" + sift::git_commit + ")");
  app.require_subcommand(1);
  // Usage errors read like every other error (subcommands inherit this).
  app.failure_message([](const CLI::App* a, const CLI::Error& e) {
    const auto chosen = a->get_subcommands();  // the subcommand parsed so far, if any
    const std::string cmd = chosen.empty() ? std::string("sift") : "sift " + chosen.front()->get_name();
    return fmt::format("error: {} ({} --help)\n", e.what(), cmd);
  });

  CommonOptions run_o, pde_o, check_o;
  int threads = 0, ranks = 0;
  bool resume = false;
  std::string report_dir;
  auto* run = app.add_subcommand("run", "the whole case: DEM, coarse-graining, fits, PDE, verdict");
  add_case_options(run, run_o, true);
  run->add_option("--threads", threads, "OpenMP threads (overrides dem.threads)")
      ->check(CLI::Range(1, 256));
  run->add_option("--ranks", ranks, "MPI ranks of LAMMPS (dem.engine = \"lammps\"; mpirun, or "
                                     "srun inside a Slurm allocation)")
      ->check(CLI::Range(1, 1 << 20));
  run->add_flag("--resume", resume, "continue an interrupted run from its checkpoint");
  run->add_option("--report", report_dir, "report folder (default: OUTPUT name + _report)")
      ->check(output_path);

  auto* pde = app.add_subcommand("pde", "only the [pde] part, with exact-solution errors");
  add_case_options(pde, pde_o, true);

  bool list_keys = false;
  auto* check = app.add_subcommand("check", "validate a case, print the resolved parameters");
  check->add_option("CASE", check_o.case_path, "case file (TOML)")->check(CLI::ExistingFile);
  check->add_option("--set", check_o.sets, "override a case key: --set dotted.key=value");
  check->add_flag("--keys", list_keys, "print the reference of every case key (Markdown)");

  std::vector<std::string> cg_inputs, cg_contacts;
  std::string cg_from, cg_config;
  CommonOptions cg_o;
  auto* cg = app.add_subcommand(
      "cg", "coarse-grain stored frames again, or another code's run (--from; docs/interop.md)");
  cg->add_option("INPUT", cg_inputs,
                 "run file with frames; with --from: MercuryDPM NAME, or LAMMPS/LIGGGHTS dump "
                 "custom files")
      ->required();
  cg->add_option("--from", cg_from, "read another code's run: mercurydpm | lammps | liggghts");
  cg->add_option("--contacts", cg_contacts, "LAMMPS/LIGGGHTS dump local files of the contacts");
  cg->add_option("--config", cg_config,
                 "with --from: TOML with [interop] (species, units, box) and case keys ([cg], dem.angle)")
      ->check(CLI::ExistingFile);
  cg->add_option("--set", cg_o.sets,
                 "override a key: --set cg.key=value (with --from also dem.* and interop.*)");
  cg->add_option("-o,--output", cg_o.output, "run file to write (default: INPUT name + _cg.h5)")
      ->check(output_path);
  cg->add_flag("--force", cg_o.force, "overwrite an existing output");
  cg->add_flag("-q,--quiet", cg_o.quiet, "no progress output");

  coupling::CrosscheckOptions cross_o;
  bool cross_no_plots = false;
  auto* cross = app.add_subcommand(
      "crosscheck", "the case on sift's engine and on LAMMPS, statistics compared (docs/engines.md)");
  cross->add_option("CASE", cross_o.case_path, "case file (TOML)")->required()->check(CLI::ExistingFile);
  cross->add_option("--set", cross_o.sets, "override a case key on both engines");
  cross->add_option("--set-lammps", cross_o.lammps_sets,
                    "override a key on the LAMMPS side only (to see the comparison fail)");
  cross->add_option("--seeds", cross_o.seeds, "realisations per engine (dem.seed, seed + 1, ...)")
      ->check(CLI::Range(1, 1000));
  cross->add_option("--ranks", cross_o.ranks, "MPI ranks of each LAMMPS run")->check(CLI::Range(1, 1 << 20));
  cross->add_option("-o,--output", cross_o.output_dir, "folder of the runs and the report (default: CASE name + _crosscheck)")
      ->check(output_path);
  cross->add_flag("--no-plots", cross_no_plots, "no PNG plots");
  cross->add_flag("-q,--quiet", cross_o.quiet, "no progress output");

  std::string sweep_path;
  coupling::SweepOptions sweep_o;
  auto* sweep = app.add_subcommand("sweep", "a parameter study (under mpirun, spread over the ranks)");
  sweep->add_option("SWEEP", sweep_path, "sweep file (TOML)")->required()->check(CLI::ExistingFile);
  sweep->add_option("-o,--output", sweep_o.output_dir,
                    "folder for the run files and the summary (default: SWEEP name + _sweep)")
      ->check(output_path);
  sweep->add_option("--threads", sweep_o.threads, "OpenMP threads per rank (overrides threads_per_rank)")
      ->check(CLI::Range(1, 256));
  sweep->add_flag("--reports", sweep_o.reports, "draw every run's report plots too");
  sweep->add_flag("--dry-run", sweep_o.dry_run,
                  "validate and list the runs with their estimated wall time; start nothing");
  sweep->add_flag("-q,--quiet", sweep_o.quiet, "no progress output");

  // An unknown first word is a mistyped command, not a missing one (CLI11 would say "A
  // subcommand is required").
  std::string names;
  bool known = false;
  for (const auto* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
    known = known || (argc > 1 && sub->check_name(argv[1]));
  }
  if (argc > 1 && argv[1][0] != '-' && !known) {
    fmt::print(stderr, "error: unknown command '{}' (commands: {}; sift --help)\n",
               sift::quote_for_message(argv[1], 60), names);
    return exit_usage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? exit_ok : exit_usage;
  }

  try {
    for (const auto* sets : {&run_o.sets, &pde_o.sets, &check_o.sets, &cg_o.sets, &cross_o.sets})
      coupling::refuse_repeated_overrides(*sets, "--set");
    coupling::refuse_repeated_overrides(cross_o.lammps_sets, "--set-lammps");
    if (*check) {
      if (list_keys) return keys_command(stdout);
      if (check_o.case_path.empty()) {
        fmt::print(stderr, "error: sift check: a CASE file is required (or --keys)\n");
        return exit_usage;
      }
      return check_command(check_o.case_path, check_o.sets, stdout);
    }
    if (*pde) {
      const auto c = coupling::read_case(pde_o.case_path, pde_o.sets);
      coupling::OutputOptions oo;
      oo.output = pde_o.output.empty() ? default_output(pde_o.case_path, "_pde.h5") : pde_o.output;
      oo.force = pde_o.force;
      oo.quiet = pde_o.quiet;
      return pde_command(c, oo, stdout);
    }
    if (*run) {
      std::vector<std::string> sets = run_o.sets;
      if (threads > 0) sets.push_back(fmt::format("dem.threads={}", threads));
      const auto c = coupling::read_case(run_o.case_path, sets);
      coupling::RunCaseOptions ro;
      ro.output = run_o.output.empty() ? default_output(run_o.case_path, ".h5") : run_o.output;
      ro.force = run_o.force;
      ro.quiet = run_o.quiet;
      ro.resume = resume;
      ro.report_dir = report_dir;
      if (ranks > 0 && c.engine != coupling::DemEngine::lammps)
        throw ConfigError("--ranks", 0, "--ranks", std::to_string(ranks),
                          "MPI ranks are for the LAMMPS engine; sift's engine uses threads",
                          "--threads N, or --set dem.engine=\"lammps\"");
      ro.ranks = ranks;
      return run_command(c, ro, stdout);
    }
    if (*cg) {
      coupling::OutputOptions oo;
      oo.output = cg_o.output.empty() ? default_output(cg_inputs.front(), "_cg.h5") : cg_o.output;
      oo.force = cg_o.force;
      oo.quiet = cg_o.quiet;
      if (!cg_from.empty()) {
        const coupling::ForeignRun foreign{cg_from, cg_inputs, cg_contacts, cg_config, cg_o.sets};
        return cg_from_command(foreign, oo, stdout);
      }
      if (cg_inputs.size() != 1 || !cg_contacts.empty() || !cg_config.empty()) {
        fmt::print(stderr, "error: sift cg: one RUN file (--contacts and --config need --from)\n");
        return exit_usage;
      }
      if (!std::filesystem::exists(cg_inputs.front())) {
        fmt::print(stderr, "error: {}: no such run file\n", cg_inputs.front());
        return exit_usage;
      }
      return cg_command(cg_inputs.front(), cg_o.sets, oo, stdout);
    }
    if (*sweep) return sweep_command(sweep_path, sweep_o, stdout);
    if (*cross) {
      cross_o.plots = !cross_no_plots;
      return crosscheck_command(cross_o, stdout);
    }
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
