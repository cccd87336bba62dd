#include "sift/coupling/workflows/run_crosscheck.hpp"

#include <fmt/core.h>

#include <cstdint>
#include <filesystem>
#include <limits>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/crosscheck/run_summary.hpp"
#include "sift/coupling/io/checkpoint.hpp"
#include "sift/coupling/io/plot_script.hpp"
#include "sift/coupling/io/run_file.hpp"
#include "sift/coupling/io/text_file.hpp"
#include "sift/coupling/workflows/run_case.hpp"
#include "sift/coupling/lammps/lammps_dem.hpp"
#include "sift/error.hpp"

namespace sift::coupling {

namespace {

namespace fs = std::filesystem;

// The largest dem.seed the case schema takes (32-bit, as LAMMPS's random seeds).
constexpr std::uint64_t max_seed = std::numeric_limits<std::int32_t>::max();

// A run of the crosscheck's folder is reused when complete and made from the same case (threads
// aside; a crosscheck started again continues where it stopped); one from another case is refused.
bool reusable(const std::string& path, const Case& c) {
  if (!fs::exists(path)) return false;
  const RunFileCase made = run_file_case(path, c);
  if (made == RunFileCase::analysis_without_pde_keys)
    throw IoError(path, "", "a run of this case made by an older sift, whose analysis ignored the "
                            "[pde] keys the case gives (q, diffusivity, depth, their files, "
                            "[pde.initial]): remove it to run it again, or use another -o");
  if (made == RunFileCase::other)
    throw IoError(path, "", "a run of another case (the case or --set changed): remove it or use "
                            "another -o");
  return true;
}

}  // namespace

CrosscheckResult run_crosscheck(const CrosscheckOptions& o) {
  if (o.seeds < 1) throw ConfigError("--seeds", 0, "--seeds", std::to_string(o.seeds), "no runs", ">= 1");
  // The engines and seeds are the crosscheck's own: a --set-lammps dem.engine="sift" compared
  // sift with itself under the label "lammps" and reported agreement, and a --set-lammps
  // dem.seed ran one seed N times.
  for (const auto* sets : {&o.sets, &o.lammps_sets})
    for (const std::string& s : *sets) {
      const std::string key = s.substr(0, s.find('='));
      const bool lammps_side = sets == &o.lammps_sets;
      if (key == "dem.engine" || (lammps_side && key == "dem.seed"))
        throw ConfigError(lammps_side ? "--set-lammps" : "--set", 0, key, s.substr(key.size() + 1),
                          key == "dem.engine" ? "crosscheck runs both engines itself"
                                              : "crosscheck gives both engines the same seeds",
                          key == "dem.engine" ? "a case key other than dem.engine"
                                              : "dem.seed with --set (both engines), and --seeds");
    }
  const std::string dir = o.output_dir.empty()
                              ? fs::path(o.case_path).stem().string() + "_crosscheck"
                              : o.output_dir;
  // Every run's case is read (and refused, exit 2) before any run starts.
  struct Planned {
    std::string engine, path;
    Case c;
  };
  std::vector<Planned> plan;
  const Case base = read_case(o.case_path, o.sets);
  if (base.dem.seed + static_cast<std::uint64_t>(o.seeds - 1) > max_seed)
    throw ConfigError("--seeds", 0, "--seeds", std::to_string(o.seeds),
                      fmt::format("dem.seed = {} and {} seeds go past the largest seed, {}",
                                  base.dem.seed, o.seeds, max_seed),
                      fmt::format("dem.seed + --seeds - 1 <= {}", max_seed));
  lammps::require_lmp();
  fs::create_directories(dir);
  for (int k = 0; k < o.seeds; ++k) {
    const auto seed = base.dem.seed + static_cast<std::uint64_t>(k);
    for (const char* engine : {"sift", "lammps"}) {
      std::vector<std::string> sets = o.sets;
      sets.push_back(fmt::format("dem.seed={}", seed));
      sets.push_back(fmt::format("dem.engine=\"{}\"", engine));
      if (std::string(engine) == "lammps")
        sets.insert(sets.end(), o.lammps_sets.begin(), o.lammps_sets.end());
      // A LAMMPS side changed on purpose is another run than the plain one: both can share a
      // folder (and the sift runs).
      const bool changed = std::string(engine) == "lammps" && !o.lammps_sets.empty();
      plan.push_back({engine,
                      fmt::format("{}/{}-seed-{}{}.h5", dir, engine, seed, changed ? "-changed" : ""),
                      read_case(o.case_path, sets)});
    }
  }
  std::vector<crosscheck::RunSummary> sift_runs, lammps_runs;
  std::vector<std::string> files;
  for (const Planned& p : plan) {
    if (!reusable(p.path, p.c)) {
      if (!o.quiet) fmt::print(stderr, "crosscheck: {} (engine {}, seed {})\n", p.path, p.engine, p.c.dem.seed);
      const std::string log = p.path.substr(0, p.path.size() - 3) + ".log";
      // Before the run, not after it: an unwritable log is found at once, and no earlier
      // attempt's log stays beside a run that then fails.
      write_text_file(log, "");
      RunCaseOptions ro;
      ro.output = p.path;
      // An attempt interrupted after a checkpoint continues from it (as a sweep's runs do); one
      // that never got that far starts again.
      ro.resume = fs::exists(checkpoint_path(p.path)) && fs::exists(p.path + ".partial");
      ro.force = true;
      ro.start_over = fmt::format("start this run over by removing {} and {}",
                                  checkpoint_path(p.path), p.path + ".partial");
      ro.how_to_continue = "start the crosscheck again to continue";
      ro.quiet = o.quiet;
      ro.plots = false;
      ro.ranks = p.engine == "lammps" ? o.ranks : 0;
      // A failed verdict is a result here, not a failure; the run's summary goes to its log.
      write_text_file(log, run_case(p.c, ro).summary);
    }
    (p.engine == "sift" ? sift_runs : lammps_runs).push_back(crosscheck::read_run_summary(p.path));
    files.push_back(p.path);
  }
  const auto verdict =
      crosscheck::compare(crosscheck::combine(sift_runs), crosscheck::combine(lammps_runs));
  std::string md = fmt::format("# sift crosscheck: {}\n\n{} seed(s) per engine, from seed {}; "
                               "runs in {}/.\n\n",
                               o.case_path, o.seeds, base.dem.seed, dir);
  if (!o.lammps_sets.empty()) {
    md += "LAMMPS side changed on purpose:";
    for (const auto& s : o.lammps_sets) md += " `" + s + "`";
    md += "\n\n";
  }
  md += crosscheck::markdown(verdict, "sift", "lammps");
  write_text_file(dir + "/summary.md", md);
  std::vector<std::string> args = {dir};
  args.insert(args.end(), files.begin(), files.end());
  if (o.plots) run_plot_script("plot_crosscheck.py", args, dir, o.quiet);
  return CrosscheckResult{md, verdict.agree};
}

}  // namespace sift::coupling
