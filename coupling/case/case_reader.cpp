#include "sift/coupling/case/case_reader.hpp"

#include <fmt/core.h>
#include <omp.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <toml++/toml.h>

#include "sift/cg/accumulator.hpp"
#include "sift/coupling/case/case_schema.hpp"
#include "sift/coupling/case/case_summary.hpp"
#include "sift/dem/scene/chute_scene.hpp"
#include "sift/continuum/integrators/time_integrators.hpp"
#include "sift/continuum/schemes/segregation_rhs.hpp"
#include "sift/continuum/solve.hpp"
#include "sift/coupling/case/profile_file.hpp"
#include "sift/error.hpp"

namespace sift::coupling {

namespace {

namespace fs = std::filesystem;

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string table_of(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? std::string() : key.substr(0, dot);
}

// The first schema key inside table `path` ("" if `path` is no table of the schema).
std::string first_key_in(const std::string& path) {
  for (const auto& s : case_schema())
    if (s.key.size() > path.size() && s.key.compare(0, path.size(), path) == 0 &&
        s.key[path.size()] == '.')
      return s.key;
  return {};
}

bool is_table_prefix(const std::string& path) { return !first_key_in(path).empty(); }

// One value to apply: from the file or from --set.
struct Entry {
  const KeySpec* spec;
  const toml::node* node;
  SourceRef src;
};

[[noreturn]] void unknown_key(const std::string& key, const SourceRef& src) {
  const std::string near = nearest_key(key);
  // A sweep's own top-level keys in a case: the file is a sweep, run by `sift sweep`.
  const bool sweep_key = key == "axes" || key == "base" || key == "set" || key == "threads_per_rank";
  const std::string problem = !near.empty() ? fmt::format("unknown key (did you mean '{}'?)", near)
                              : sweep_key   ? std::string("unknown key (a sweep file? `sift sweep "
                                                          "FILE` runs those)")
                                            : std::string("unknown key");
  throw ConfigError(src.file, src.line, key, "", problem, "the keys listed by `sift check --keys`");
}

// Walks the parsed file, rejecting keys the schema does not know, and collects the known ones.
void collect(const toml::table& table, const std::string& prefix, const std::string& file,
             std::map<std::string, Entry>& out) {
  for (const auto& [k, node] : table) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const SourceRef src{file, static_cast<int>(node.source().begin.line)};
    if (const KeySpec* spec = find_key(key)) {
      out[key] = Entry{spec, &node, src};
    } else if (node.is_table() && is_table_prefix(key)) {
      collect(*node.as_table(), key, file, out);
    } else if (is_table_prefix(key)) {
      throw ConfigError(file, src.line, key, node_text(node), "expected a table of keys",
                        fmt::format("[{}] with keys such as '{}'", key, first_key_in(key)));
    } else {
      unknown_key(key, src);
    }
  }
}

// Inputs larger than any case, sweep or interop file (a few kB), refused before parsing.
constexpr std::size_t max_toml_bytes = std::size_t{1} << 20;
constexpr int max_key_parts = 16;    // the case keys have 4 at most
constexpr int max_toml_nesting = 32;  // [ and { (arrays, inline tables) inside one another

// A cheap scan of TOML text before toml++ sees it: toml++ recurses once per part of a dotted key
// and per nesting level, so a 50 000-part key overflows the stack. Strings and comments are
// skipped; outside them, dots only join key parts (and appear once in a number or a date).
void check_toml_shape(std::string_view text, const std::string& name) {
  constexpr auto none = std::string_view::npos;
  if (text.size() > max_toml_bytes)
    throw ConfigError(name, 0, "", "", fmt::format("{} bytes of TOML", text.size()),
                      fmt::format("at most {} MiB", max_toml_bytes >> 20));
  int line = 1, depth = 0, dots = 0;
  std::size_t run = none;  // where the current (dotted) key or value began
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char ch = text[k];
    if (ch == '\n') {
      ++line;
      dots = 0;
      run = none;
    } else if (ch == '#') {
      while (k + 1 < text.size() && text[k + 1] != '\n') ++k;
    } else if (ch == '"' || ch == '\'') {
      if (run == none) run = k;
      const std::size_t q = text.substr(k, 3) == std::string(3, ch) ? 3 : 1;
      const std::string close(q, ch);
      std::size_t j = k + q;
      for (; j < text.size(); ++j) {
        if (text[j] == '\n') {
          if (q == 1) break;  // unterminated: toml++ reports it
          ++line;
        } else if (text[j] == '\\' && ch == '"' && j + 1 < text.size()) {
          if (text[++j] == '\n') {
            if (q == 1) break;
            ++line;
          }
        } else if (text.compare(j, q, close) == 0) {
          break;
        }
      }
      k = j < text.size() && text[j] == '\n' ? j - 1 : j + q - 1;
    } else if (ch == '.') {
      if (run == none) run = k;
      if (++dots >= max_key_parts) {
        std::string_view key = text.substr(run, text.find_first_of("=]\n", run) - run);
        while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.remove_suffix(1);
        throw ConfigError(name, line, std::string(key),
                          "", fmt::format("a dotted key of more than {} parts", max_key_parts),
                          fmt::format("keys of at most {} parts", max_key_parts));
      }
    } else if (ch == '[' || ch == '{') {
      if (++depth > max_toml_nesting)
        throw ConfigError(name, line, "", "",
                          fmt::format("arrays or inline tables nested more than {} deep",
                                      max_toml_nesting),
                          fmt::format("at most {} levels of [ and {{", max_toml_nesting));
      dots = 0;
      run = none;
    } else if (ch == ']' || ch == '}') {
      depth = std::max(0, depth - 1);
      dots = 0;
      run = none;
    } else if (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' ||
               ch == '+' || ch == ':' || ch == ' ' || ch == '\t') {
      if (run == none) run = k;
    } else {
      dots = 0;
      run = none;
    }
  }
}

// `--set key=value`: the value is TOML; a bare word that is not valid TOML is taken as a string.
struct Override {
  std::string key;
  std::shared_ptr<toml::table> holder;
  const toml::node* node = nullptr;
};

Override parse_override(const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set", 0, arg, "", "expected key=value", "--set dotted.key=value");
  Override o;
  o.key = arg.substr(0, eq);
  const std::string value = arg.substr(eq + 1);
  // One line, read whole: after a newline TOML would read more keys, and they were dropped.
  for (const char ch : arg)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f)
      throw ConfigError("--set", 0, o.key, value,
                        fmt::format("control character {} in --set",
                                    quote_for_message(std::string(1, ch))),
                        "--set dotted.key=value on one line, without control characters");
  check_toml_shape("v = " + value, "--set");
  try {
    o.holder = std::make_shared<toml::table>(toml::parse("v = " + value));
  } catch (const toml::parse_error&) {
    o.holder = std::make_shared<toml::table>();
    o.holder->insert("v", value);
  }
  o.node = o.holder->get("v");
  if (o.holder->size() != 1)
    throw ConfigError("--set", 0, o.key, value, "more than one value", "--set dotted.key=value");
  if (!o.node) throw ConfigError("--set", 0, o.key, value, "cannot read the value", "a TOML value");
  return o;
}

struct Checker {
  const Case& c;
  const std::map<std::string, SourceRef>& where;

  [[noreturn]] void fail(const std::string& key, const std::string& problem,
                         const std::string& allowed) const {
    SourceRef src;
    if (auto it = where.find(key); it != where.end()) src = it->second;
    else src = SourceRef{c.path, 0};
    const KeySpec* spec = find_key(key);
    throw ConfigError(src.file, src.line, key, spec ? spec->get(c) : "", problem, allowed);
  }
};

// The key a bound names, the likely typo: a key set by --set before one the case gives, else the
// first listed; and where a bound is a product of several, the one whose value multiplies it most
// against a unit value (--set pde.depth=1e-12 beside pde.q = 1 names the depth). Equal factors:
// the first listed.
struct KeyFactor {
  const char* key;
  double factor = 1.0;  // how much the key's value multiplies the product, against a value of 1
};
std::string likeliest_key(const Case& c, const Checker& check, std::initializer_list<KeyFactor> keys) {
  auto by_set = [&](const char* k) {
    const auto it = check.where.find(k);
    return it != check.where.end() && it->second.file == "--set";
  };
  for (int pass = 0; pass < 2; ++pass) {
    const char* best = nullptr;
    double most = 0.0;
    for (const KeyFactor& k : keys)
      if ((pass == 0 ? by_set(k.key) : c.is_given(k.key)) && (!best || k.factor > most))
        best = k.key, most = k.factor;
    if (best) return best;
  }
  return keys.begin()->key;
}

// What a PDE solve implies: time scales that the integrators can step at all and the explicit
// integrator's work against limits.max_pde_cell_steps. Beyond these the solve failed in SUNDIALS
// (exit 3, no key named) or ran for hours. `time_key`: the key that set p.t_end.
void check_pde_solve(const Case& c, const Checker& check, const continuum::PdeParams& p,
                     const char* time_key, const std::string& which) {
  // Advection times and diffusion times across the layer within t_end: a real study needs a few
  // (the steady state comes after about one); 1e9 is a typo (pde.q = 1e10), not a study.
  constexpr double max_time_scales = 1e9;
  const continuum::SegregationRhs rhs(p);
  const double transits = rhs.max_abs_q() * p.t_end / p.h;
  const double diffusions = rhs.max_D() * p.t_end / (p.h * p.h);
  const char* q_key = c.pde_q_file.empty() ? "pde.q" : "pde.q_file";
  const char* D_key = c.pde_D_file.empty() ? "pde.diffusivity" : "pde.diffusivity_file";
  if (!(transits <= max_time_scales))
    check.fail(likeliest_key(c, check, {{q_key, rhs.max_abs_q()}, {"pde.depth", 1.0 / p.h},
                                        {time_key, p.t_end}}),
               fmt::format("{}: |q| t_end / depth = {:.3g} transits of the layer", which, transits),
               fmt::format("at most {:.0e} (the steady state comes after about one)", max_time_scales));
  // And at least 1e-12 of the layer's fastest time: a solve that short changes phi by less
  // than round-off, and SUNDIALS refused t_end = 1e-200 (ILL_INPUT, exit 3 naming no key).
  constexpr double min_time_scales = 1e-12;
  if (std::max(transits, diffusions) > 0.0 && !(std::max(transits, diffusions) >= min_time_scales))
    check.fail(time_key,
               fmt::format("{}: {:.3g} transits and {:.3g} diffusion times of the layer: phi would "
                           "not change by more than round-off",
                           which, transits, diffusions),
               fmt::format("at least {:.0e} of the layer's fastest time (depth/|q|, depth^2/D)",
                           min_time_scales));
  if (!(diffusions <= max_time_scales))
    check.fail(likeliest_key(c, check, {{D_key, rhs.max_D()}, {"pde.depth", 1.0 / (p.h * p.h)},
                                        {time_key, p.t_end}}),
               fmt::format("{}: D t_end / depth^2 = {:.3g} diffusion times of the layer", which,
                           diffusions),
               fmt::format("at most {:.0e}", max_time_scales));
  if (continuum::resolved_integrator(p) != continuum::Integrator::erk) return;
  const double dt = continuum::erk_ssp_step(rhs, p.cfl);
  const double cell_steps = std::isfinite(dt) ? p.cells * std::ceil(p.t_end / dt) : 0.0;
  if (!(cell_steps <= c.limits.max_pde_cell_steps))
    check.fail(likeliest_key(c, check, {{"pde.cfl"}, {q_key}, {D_key}, {"pde.cells"}, {"pde.depth"},
                                        {time_key}}),
               fmt::format("{}: the explicit integrator needs {:.3g} cells x steps ({} cells, step "
                           "{:.3g} from pde.cfl), more than limits.max_pde_cell_steps = {:.3g}",
                           which, cell_steps, p.cells, c.units.to_user(dt, Dim::time),
                           c.limits.max_pde_cell_steps),
               "fewer cells, a larger pde.cfl, pde.integrator = \"cvode\", a smaller q or D, or "
               "raise limits.max_pde_cell_steps");
}

// sift pde's solve, and sift run's seeded PDE where the case fixes q or D (DESIGN §6; else its
// q and D come from the DEM): that one runs over at most dem.t_end, on pde.depth or the settled
// layer's depth, on pde.cells or the comparison grid. Also output times the integrators can
// tell from t = 0.
void check_pde_work(const Case& c, const Checker& check) {
  const auto& p = c.pde;
  // The smallest output time (besides 0) the integrators step to, relative to t_end.
  constexpr double min_output_fraction = 1e-12;
  for (double t : p.output_times)
    if (t > 0.0 && t < min_output_fraction * p.t_end)
      check.fail("pde.output_times",
                 fmt::format("{:g} is closer to t = 0 than the integrators step", t),
                 fmt::format("0, or at least {:g} pde.t_end", min_output_fraction));
  check_pde_solve(c, check, p, "pde.t_end", "sift pde");
  const bool run_fixes = c.is_given("pde.q") || !c.pde_q_file.empty() ||
                         c.is_given("pde.diffusivity") || !c.pde_D_file.empty();
  if (!run_fixes) return;
  continuum::PdeParams run = p;
  // What the case does not fix comes from the DEM, unknown here: a q not given is no part of the
  // bound (sift pde's default q = 1 is not the DEM's).
  if (!c.is_given("pde.q") && c.pde_q_file.empty()) {
    run.q = 0.0;
    run.q_profile = {};
  }
  if (!c.is_given("pde.diffusivity") && c.pde_D_file.empty()) {
    run.D = 0.0;
    run.D_profile = {};
  }
  run.t_end = c.dem.t_end;
  run.output_times.clear();
  if (!c.is_given("pde.depth")) run.h = dem::settled_depth(c.dem);
  if (!c.is_given("pde.cells")) run.cells = run_comparison_cells;
  check_pde_solve(c, check, run, "dem.t_end", "sift run's PDE");
}

// Whose frames the case's coarse-graining samples: the run's own (sift check, sift run), frames
// a sift run stored (sift cg RUN.h5), or another code's (sift cg --from).
enum class Frames { run, stored, foreign };

void resolve_and_check(Case& c, const std::map<std::string, SourceRef>& where, Frames frames) {
  const bool foreign = frames == Frames::foreign;
  const Checker check{c, where};
  auto& d = c.dem;
  const double eps = 1e-9;

  if (c.is_given("dem.units.d_s") || c.is_given("dem.units.density") ||
      c.is_given("dem.units.gravity")) {
    for (const char* k : {"dem.units.d_s", "dem.units.density", "dem.units.gravity"})
      if (!c.is_given(k))
        throw ConfigError(c.path, 0, k, "", "[dem.units] needs d_s, density and gravity together",
                          "all three keys, or none for a scaled case");
    // Every SI output is a scaled value times a product of these scales: each must be a normal
    // double (d_s = 1e-120 m made the mass scale underflow to 0 and every density NaN, with
    // exit 1 and no word). Named: the key farthest from a lab-scale value.
    const double L = c.units.length(), T = c.units.time(), M = c.units.mass();
    const double scales[] = {L, T, M, L / T, L * L / T, M / (L * L * L), M / (L * L),
                             M * L / (T * T), M / (L * T * T)};
    if (!std::all_of(std::begin(scales), std::end(scales), [](double v) { return std::isnormal(v); })) {
      const struct {
        const char* key;
        double value, typical;
      } given[] = {{"dem.units.d_s", c.units.d_s, 1e-3},
                   {"dem.units.density", c.units.density, 2.5e3},
                   {"dem.units.gravity", c.units.gravity, 9.81}};
      const auto* worst = std::max_element(std::begin(given), std::end(given), [](auto& a, auto& b) {
        return std::abs(std::log10(a.value / a.typical)) < std::abs(std::log10(b.value / b.typical));
      });
      check.fail(worst->key,
                 fmt::format("the unit scales overflow or underflow a double (length {:g} m, time "
                             "{:g} s, mass {:g} kg, stress {:g} Pa)",
                             L, T, M, M / (L * T * T)),
                 "d_s, density and gravity whose mass, time and stress scales are normal doubles");
    }
  }

  if (!c.is_given("dem.n_large"))
    d.n_large = static_cast<int>(std::lround(d.n_small / std::pow(d.size_ratio, 3)));
  if (d.n_small + d.n_large < 1) check.fail("dem.n_small", "no flowing particles", ">= 1 in all");

  // strtod, not stod: the schema accepted N as strtod read it, and stod throws on a subnormal.
  if (!c.time_step_rule.empty())
    d.time_step = d.contact_time / std::strtod(c.time_step_rule.c_str() + 3, nullptr);
  if (!(d.time_step > 0) || !std::isfinite(d.time_step))
    check.fail("dem.time_step", "not a finite step (contact_time / N overflows)",
               "> 0, or \"tc/N\" with N >= 10");
  if (d.time_step > d.contact_time / 10 * (1 + eps) && !d.allow_large_time_step)
    check.fail("dem.time_step", fmt::format("larger than contact_time/10 = {}",
                                            c.units.to_user(d.contact_time / 10, Dim::time)),
               "<= contact_time/10, or set dem.allow_large_time_step = true");
  if (d.time_step > d.contact_time && d.allow_large_time_step)
    check.fail("dem.time_step", "larger than the contact time itself", "< contact_time");
  // The scene's and the engine's own preconditions, so that what check accepts, run can start.
  for (const auto& bad : dem::check_chute_scene(d)) {
    if (foreign && bad.engine_only) continue;  // another code ran these contacts
    std::string allowed = bad.allowed;
    if (bad.length_bound > 0)
      allowed += fmt::format(" = {}", c.units.to_user(bad.length_bound, Dim::length));
    if (bad.time_bound > 0)
      allowed += fmt::format(" {:.4g}", c.units.to_user(bad.time_bound, Dim::time));
    std::string problem = bad.problem;
    // In an SI case the contacts' softness against the weight is also gravity's (a typo there
    // makes every contact too soft).
    if (bad.time_bound > 0 && c.units.si)
      problem += fmt::format(" (it grows as dem.units.gravity x contact_time^2; gravity = {:g} m/s^2)",
                             c.units.gravity);
    check.fail("dem." + std::string(bad.field), problem, allowed);
  }
  // Work and memory the case implies, against [limits].
  const double n_particles = static_cast<double>(d.n_small) + d.n_large +
                             static_cast<double>(dem::base_particle_target(d));
  if (n_particles > c.limits.max_particles)
    check.fail(c.is_given("dem.width") && !c.is_given("dem.length") ? "dem.width" : "dem.length",
               fmt::format("the scene needs about {:.3g} particles (flowing + base), more than "
                           "limits.max_particles = {:.3g}",
                           n_particles, c.limits.max_particles),
               "a smaller box or fewer particles, or raise limits.max_particles");
  const double steps = std::ceil(d.t_end / d.time_step);
  if (!(n_particles * steps <= c.limits.max_particle_steps))
    check.fail(likeliest_key(c, check, {{"dem.t_end", d.t_end}, {"dem.time_step", 1.0 / d.time_step}}),
               fmt::format("{:.3g} particles x {:.3g} steps = {:.3g} particle-steps, more than "
                           "limits.max_particle_steps = {:.3g}",
                           n_particles, steps, n_particles * steps, c.limits.max_particle_steps),
               "a larger time step or a shorter run, or raise limits.max_particle_steps");

  // Coarse-graining windows follow t_end unless given.
  auto& cg = c.cg;
  if (!c.is_given("cg.steady_window")) {
    cg.steady_t0 = d.t_end / 2;
    cg.steady_t1 = d.t_end;
  }
  if (!c.is_given("cg.windows.length")) cg.windows.length = d.t_end / 20;
  if (!c.is_given("cg.windows.stop")) cg.windows.stop = d.t_end - cg.windows.length;
  if (cg.steady_t1 > d.t_end * (1 + eps))
    check.fail("cg.steady_window", "ends after dem.t_end", "t1 <= dem.t_end");
  if (cg.windows.stop < cg.windows.start)
    check.fail("cg.windows.stop", "before cg.windows.start", ">= cg.windows.start");
  if (cg.windows.stop + cg.windows.length > d.t_end * (1 + eps))
    check.fail("cg.windows.stop", "the last window ends after dem.t_end",
               "stop + length <= dem.t_end");
  if (cg.dz > cg.width) check.fail("cg.dz", "coarser than the kernel width", "<= cg.width");
  {
    // Every window keeps its blocks' sums and fields on every profile node (all of them, to the
    // end of the run), and the overlap record one value per window length.
    const double nodes = estimated_profile_nodes(c);
    const double windows = (cg.windows.stop - cg.windows.start) / cg.windows.length + 2;
    const double per = cg::held_values_per_node_window(cg.blocks);
    const double intervals = d.t_end / cg.windows.length;
    const double values = nodes * windows * per + intervals;
    if (!(values <= c.limits.max_profile_values)) {
      const char* key = nodes * windows * per < intervals ? "cg.windows.length"
                        : cg.blocks > std::max(nodes, windows) ? "cg.blocks"
                        : nodes > windows                      ? "cg.dz"
                                                               : "cg.windows.length";
      check.fail(key,
                 fmt::format("about {:.3g} profile nodes x {:.3g} windows x {:.4g} values "
                             "({} blocks) + {:.3g} overlap intervals = {:.3g} values ({:.3g} GB) "
                             "held in memory, more than limits.max_profile_values = {:.3g}",
                             nodes, windows, per, cg.blocks, intervals, values, values * 8e-9,
                             c.limits.max_profile_values),
                 "a coarser cg.dz, longer windows or fewer cg.blocks, or raise "
                 "limits.max_profile_values");
    }
  }
  if (cg.sample_interval < d.time_step * (1 - eps))
    check.fail("cg.sample_interval", "shorter than the time step", ">= dem.time_step");
  if (cg.sample_interval > cg.windows.length * (1 + eps))
    check.fail("cg.sample_interval", "longer than a transient window", "<= cg.windows.length");
  // A steady window shorter than the sample interval gets one sample at most, often none, and
  // /fit/steady would silently be missing.
  if (cg.steady_t1 > cg.steady_t0 &&
      cg.steady_t1 - cg.steady_t0 < cg.sample_interval * (1 - eps))
    check.fail("cg.steady_window",
               fmt::format("shorter than cg.sample_interval = {}: no sample would fall in it",
                           c.units.to_user(cg.sample_interval, Dim::time)),
               "t1 - t0 >= cg.sample_interval");
  // sift's engine needs every thread it asks for (its row ranges are fixed per thread): under
  // OMP_THREAD_LIMIT it stopped with exit 3 after the run file was made, leaving a .partial no
  // command could continue.
  if (frames == Frames::run && c.engine == DemEngine::sift && d.threads > omp_get_thread_limit())
    check.fail("dem.threads",
               fmt::format("more threads than OMP_THREAD_LIMIT = {} allows", omp_get_thread_limit()),
               fmt::format("at most {} (--threads or dem.threads), or raise OMP_THREAD_LIMIT",
                           omp_get_thread_limit()));
  if (frames == Frames::run) {
    // The coarse-graining's time: with cg.dz = 0.001 and a sample every step it was 22 s a sample
    // for thousands of samples, and check said nothing. (sift cg samples stored frames, as many
    // as the run stored: its progress line shows them.)
    const CgWork w = estimated_cg_work(c);
    if (!(w.terms <= c.limits.max_cg_kernel_terms)) {
      // Named: of the keys --set (else the case) gives, the one whose value, back at its
      // default, would cut the work most.
      auto factor_of = [&](auto back_to_default) {
        Case d = c;
        back_to_default(d.cg);
        return w.terms / estimated_cg_work(d).terms;
      };
      const cg::CgParams defaults;
      const double dz_factor = factor_of([&](cg::CgParams& p) { p.dz = defaults.dz; });
      const double interval_factor =
          factor_of([&](cg::CgParams& p) { p.sample_interval = defaults.sample_interval; });
      check.fail(likeliest_key(c, check, {{"cg.dz", dz_factor},
                                          {"cg.sample_interval", interval_factor}}),
                 fmt::format("about {:.3g} samples x {:.3g} kernel terms ({:.3g} profile nodes, "
                             "{:.3g} particles and contacts) = {:.3g}, more than "
                             "limits.max_cg_kernel_terms = {:.3g} (about {:.2g} h)",
                             w.samples, w.terms / w.samples, w.nodes, w.items, w.terms,
                             c.limits.max_cg_kernel_terms, w.seconds / 3600),
                 "a coarser cg.dz or a longer cg.sample_interval, or raise "
                 "limits.max_cg_kernel_terms");
    }
  }

  auto& o = c.output;
  if (o.frames_interval > 0 && o.frames_interval < d.time_step * (1 - eps))
    check.fail("output.frames_interval", "shorter than the time step", "0, or >= dem.time_step");
  if (o.contacts && o.frames_interval == 0)
    check.fail("output.contacts", "contacts are stored with frames, and frames are off",
               "set output.frames_interval > 0");

  // What the LAMMPS engine cannot do (coupling/lammps/): refused here, not after the start.
  if (c.engine == DemEngine::lammps) {
    const std::string with = "with dem.engine = \"lammps\"";
    if (d.settle_speed > 0)
      check.fail("dem.settle_speed", "no settling phase " + with, "0, or dem.engine = \"sift\"");
    if (o.frames_interval > 0)
      check.fail("output.frames_interval",
                 "LAMMPS's dumps are coarse-grained as they come and removed, not stored as frames",
                 "0 " + with + ", or dem.engine = \"sift\"");
    const double n = cg.sample_interval / d.time_step;
    if (std::abs(n - std::round(n)) > 1e-6 * n)
      check.fail("cg.sample_interval",
                 fmt::format("{:.6g} time steps, not a whole number: LAMMPS dumps every N steps", n),
                 "a multiple of dem.time_step " + with);
    // LAMMPS's pair granular has one lever arm convention (dem::LeverArm).
    if (d.lever_arm != dem::LeverArm::lammps) {
      if (c.is_given("dem.lever_arm"))
        check.fail("dem.lever_arm",
                   "LAMMPS's pair granular takes the full radius in the surface velocity",
                   "\"lammps\" (or unset) " + with + ", or dem.engine = \"sift\"");
      d.lever_arm = dem::LeverArm::lammps;
    }
    // LAMMPS keeps its neighbour skin (dem.skin) fixed.
    if (d.adaptive_skin) {
      if (c.is_given("dem.adaptive_skin"))
        check.fail("dem.adaptive_skin", "LAMMPS's neighbour skin is dem.skin, fixed",
                   "false (or unset) " + with + ", or dem.engine = \"sift\"");
      d.adaptive_skin = false;
    }
    // LAMMPS's linear_history divides by k_t when a contact slides.
    if (!(d.tangential_stiffness_ratio > 0))
      check.fail("dem.tangential_stiffness_ratio", "no tangential spring " + with,
                 "> 0 " + with);
  }

  auto& p = c.pde;
  if (!p.output_times.empty() &&
      p.output_times.back() > p.t_end * (1 + continuum::output_time_tolerance))
    check.fail("pde.output_times", "a time after pde.t_end", "every time <= pde.t_end");
  // central4 (unlimited fourth-order fluxes) has no IMEX split and no meaning without diffusion.
  if (p.scheme == continuum::Scheme::central4) {
    if (p.integrator != continuum::Integrator::automatic &&
        p.integrator != continuum::Integrator::cvode)
      check.fail("pde.integrator", "central4 has no IMEX split or explicit form",
                 "\"auto\" or \"cvode\" with pde.scheme = \"central4\"");
    if (c.is_given("pde.cells") && p.cells < 4)
      check.fail("pde.cells", "central4's stencil spans 4 cells", ">= 4 with pde.scheme = \"central4\"");
  }
  const bool profile = p.initial.kind == continuum::InitialKind::profile;
  if (profile && c.pde_initial_file.empty())
    check.fail("pde.initial.kind", "a profile needs pde.initial.file", "set pde.initial.file");
  if (!profile && !c.pde_initial_file.empty())
    check.fail("pde.initial.file", "only read when pde.initial.kind = \"profile\"",
               "remove it, or set kind = \"profile\"");
  auto src_of = [&](const std::string& k) {
    auto it = where.find(k);
    return it == where.end() ? SourceRef{c.path, 0} : it->second;
  };
  if (profile)
    p.initial.profile = read_profile_file(c, "pde.initial.file", c.pde_initial_file,
                                          src_of("pde.initial.file"), {Dim::none, 0.0, 1.0});
  if (!c.pde_q_file.empty())
    p.q_profile = read_profile_file(c, "pde.q_file", c.pde_q_file, src_of("pde.q_file"),
                                    {Dim::velocity, 0.0, 1e300});
  if (!c.pde_D_file.empty())
    p.D_profile = read_profile_file(c, "pde.diffusivity_file", c.pde_D_file,
                                    src_of("pde.diffusivity_file"), {Dim::diffusivity, 0.0, 1e300});
  for (const auto* prof : {&p.initial.profile, &p.q_profile, &p.D_profile}) {
    if (prof->empty()) continue;
    if (prof->z.front() > eps * p.h || prof->z.back() < p.h * (1 - eps))
      check.fail(prof == &p.initial.profile ? "pde.initial.file"
                 : prof == &p.q_profile     ? "pde.q_file"
                                            : "pde.diffusivity_file",
                 "profile does not cover [0, pde.depth]", "z from 0 to depth");
  }
  // A profile file's z are heights on [0, pde.depth]; in sift run, where the depth is otherwise
  // the DEM's, the seeded PDE then runs on pde.depth. Without it the file's heights would be read
  // on a depth it was not written for.
  if (!c.is_given("pde.depth"))
    for (const auto& [key, file] : {std::pair{"pde.q_file", &c.pde_q_file},
                                    std::pair{"pde.diffusivity_file", &c.pde_D_file},
                                    std::pair{"pde.initial.file", &c.pde_initial_file}})
      if (!file->empty())
        check.fail(key, "a profile file without pde.depth: its z are heights on [0, pde.depth]",
                   "give pde.depth (in sift run the seeded PDE then runs on it, not on the "
                   "DEM's depth)");
  // Central fluxes have no dissipation of their own: without diffusion (cell Peclet number
  // infinite) they oscillate without bound and the solution leaves [0, 1], then turns NaN; and
  // central4 means nothing without it. sift pde solves with the case's D (sift run with its fitted
  // D, and falls back to MUSCL where none was fitted), so the case's D must allow the solve: a
  // diffusivity file of zeros no more than pde.diffusivity = 0 (it passed, and the solve failed
  // with exit 3 naming no key).
  if ((p.scheme == continuum::Scheme::central || p.scheme == continuum::Scheme::central4) &&
      !continuum::SegregationRhs(p).has_diffusion()) {
    const char* scheme = p.scheme == continuum::Scheme::central ? "central" : "central4";
    check.fail(c.pde_D_file.empty() ? "pde.diffusivity" : "pde.diffusivity_file",
               fmt::format("{} fluxes need diffusion{}", scheme,
                           !c.pde_D_file.empty()
                               ? ": the file's D is 0 at every inner face of the pde.cells grid"
                           : c.is_given("pde.diffusivity")
                               ? ""
                               : ", and pde.diffusivity is not given (sift pde solves with D = 0, "
                                 "and sift run's fitted D may be 0)"),
               fmt::format("D > 0 (pde.diffusivity, or pde.diffusivity_file with some D > 0) "
                           "with pde.scheme = \"{}\", or another scheme",
                           scheme));
  }
  check_pde_work(c, check);
}

Case read(const toml::table& root, const std::string& name, const std::vector<std::string>& overrides,
          Frames frames = Frames::run) {
  Case c;
  c.path = name;
  c.time_step_rule = "tc/50";

  std::map<std::string, Entry> entries;
  collect(root, "", name, entries);

  std::vector<Override> sets;
  for (const auto& arg : overrides) {
    Override o = parse_override(arg);
    if (!find_key(o.key) && is_table_prefix(o.key))
      throw ConfigError("--set", 0, o.key, "", "a table, not a value",
                        fmt::format("--set {}.KEY=value, e.g. '{}'", o.key, first_key_in(o.key)));
    if (!find_key(o.key)) unknown_key(o.key, SourceRef{"--set", 0});
    sets.push_back(std::move(o));
  }

  std::map<std::string, SourceRef> where;
  auto apply = [&](bool units_pass) {
    for (const auto& spec : case_schema()) {
      const bool is_units = spec.key.rfind("dem.units.", 0) == 0;
      if (is_units != units_pass) continue;
      if (auto it = entries.find(spec.key); it != entries.end()) {
        spec.set(c, *it->second.node, it->second.src);
        c.given.insert(spec.key);
        where[spec.key] = it->second.src;
      }
      for (const auto& o : sets) {
        if (o.key != spec.key) continue;
        spec.set(c, *o.node, SourceRef{"--set", 0});
        c.given.insert(spec.key);
        where[spec.key] = SourceRef{"--set", 0};
      }
    }
    if (units_pass)
      c.units.si = c.is_given("dem.units.d_s") || c.is_given("dem.units.density") ||
                   c.is_given("dem.units.gravity");
  };
  apply(true);
  apply(false);
  resolve_and_check(c, where, frames);
  return c;
}

}  // namespace

void refuse_repeated_overrides(const std::vector<std::string>& overrides, const std::string& flag) {
  std::map<std::string, std::string> seen;
  for (const std::string& arg : overrides) {
    const auto eq = arg.find('=');
    if (eq == std::string::npos) continue;  // parse_override names the missing '='
    const std::string key = arg.substr(0, eq), value = arg.substr(eq + 1);
    const auto [it, fresh] = seen.emplace(key, value);
    if (!fresh)
      throw ConfigError(flag, 0, key, value,
                        fmt::format("given twice on the command line ({}={} before it)", key,
                                    quote_for_message(it->second)),
                        fmt::format("one {} per key", flag));
  }
}

toml::table parse_toml(const std::string& text, const std::string& name) {
  check_toml_shape(text, name);
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw ConfigError(name, static_cast<int>(e.source().begin.line), "", "",
                      fmt::format("invalid TOML: {}", e.description()), "");
  }
}

Case read_case_text(const std::string& text, const std::string& name,
                    const std::vector<std::string>& overrides) {
  return read(parse_toml(text, name), name, overrides);
}

Case read_stored_case_text(const std::string& text, const std::string& name,
                           const std::vector<std::string>& overrides) {
  return read(parse_toml(text, name), name, overrides, Frames::stored);
}

Case read_foreign_case_text(const std::string& text, const std::string& name,
                            const std::vector<std::string>& overrides) {
  return read(parse_toml(text, name), name, overrides, Frames::foreign);
}

std::string read_text_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (fs::is_directory(st))
    throw ConfigError(path, 0, "", "", "the " + what + " is a directory", "a TOML file");
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw ConfigError(path, 0, "", "", "the " + what + " is not a regular file (a device or a pipe)",
                      "a TOML file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, 0, "", "", "cannot open the " + what, "a readable TOML file");
  // At most one byte more than allowed: a huge file (or one that grows) is refused, not read.
  std::string text(max_toml_bytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > max_toml_bytes)
    throw ConfigError(path, 0, "", "", "the " + what + " is larger than 1 MiB",
                      "a TOML file of at most 1 MiB");
  return text;
}

Case read_case(const std::string& path, const std::vector<std::string>& overrides) {
  return read_case_text(read_text_file(path, "case file"), path, overrides);
}

std::string format_case(const Case& c) {
  std::string out = case_text_marker;
  std::string table = "\x01";
  for (const auto& spec : case_schema()) {
    if (spec.key.rfind("dem.units.", 0) == 0 && !c.units.si) continue;
    const std::string t = table_of(spec.key);
    if (t != table) {
      out += fmt::format("{}[{}]\n", out == case_text_marker ? "" : "\n", t);
      table = t;
    }
    const std::string value = spec.get(c);
    if (spec.type == "string" && value == "\"\"") continue;  // unset optional file
    if (spec.default_by_subcommand && !c.is_given(spec.key)) {
      out += fmt::format("# {}: not given: {}\n", spec.key.substr(t.size() + 1),
                         spec.default_override);
      continue;
    }
    out += fmt::format("{} = {}\n", spec.key.substr(t.size() + 1), value);
  }
  return out;
}

std::string upgraded_case_text(const std::string& stored) {
  return stored.starts_with(case_text_marker) ? stored : without_run_ignored_pde_keys(stored);
}

std::string without_case_lines(
    const std::string& text,
    const std::function<bool(std::string_view table, std::string_view line)>& drop) {
  std::string out, table;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    end = end == std::string::npos ? text.size() : end + 1;
    const std::string_view line(text.data() + at, end - at);
    if (const std::string_view bare = line.substr(0, line.find('\n'));
        bare.size() > 2 && bare.front() == '[' && bare.back() == ']')
      table = std::string(bare.substr(1, bare.size() - 2));
    if (!drop(table, line)) out.append(line);
    at = end;
  }
  return out;
}

std::string comparable_case_text(const std::string& text) {
  return without_case_lines(text, [](std::string_view table, std::string_view line) {
    return table == "limits" || line.starts_with("threads = ") || line.starts_with("#");
  });
}

std::string without_run_ignored_pde_keys(const std::string& stored) {
  // The keys sift run ignored before, by table.
  const std::map<std::string, std::vector<std::string>, std::less<>> ignored = {
      {"pde", {"q", "diffusivity", "depth", "q_file", "diffusivity_file"}},
      {"pde.initial", {"kind", "phi_large", "file"}}};
  return without_case_lines(stored, [&](std::string_view table, std::string_view line) {
    const auto it = ignored.find(table);
    if (it == ignored.end()) return false;
    return std::any_of(it->second.begin(), it->second.end(),
                       [&](const std::string& key) { return line.starts_with(key + " = "); });
  });
}

std::string case_reference_markdown() {
  std::string out = "| key | type | default | unit | allowed | meaning |\n|---|---|---|---|---|---|\n";
  Case defaults;
  defaults.time_step_rule = "tc/50";
  for (const auto& spec : case_schema()) {
    std::string def = spec.default_override.empty() ? spec.get(defaults) : spec.default_override;
    if (spec.key == "cg.steady_window") def = "[t_end/2, t_end]";
    if (spec.key == "cg.windows.length") def = "t_end/20";
    if (spec.key == "cg.windows.stop") def = "t_end - length";
    if (spec.key.rfind("dem.units.", 0) == 0) def = "absent (scaled case)";
    if (def == "\"\"") def = "none";
    auto esc = [](std::string s) {
      std::string r;
      for (char ch : s) r += ch == '|' ? std::string("\\|") : std::string(1, ch);
      return r;
    };
    out += fmt::format("| `{}` | {} | `{}` | {} | {} | {} |\n", spec.key, spec.type, esc(def),
                       spec.unit, esc(spec.allowed), esc(spec.doc));
  }
  return out;
}

std::string nearest_key(const std::string& key) {
  // A key outside its table (restitution for dem.restitution, [dem.unit] for [dem.units]): the
  // same last part in another table is the likeliest meaning, however far the whole name is.
  // Of several (cg.length: dem.length, cg.windows.length), the one sharing the most of the table.
  const std::string last = key.substr(key.rfind('.') + 1);
  std::string same_last;
  std::size_t shared = 0;
  for (const auto& s : case_schema()) {
    if (s.key == key || s.key.substr(s.key.rfind('.') + 1) != last) continue;
    std::size_t n = 0;
    while (n < key.size() && n < s.key.size() && key[n] == s.key[n]) ++n;
    if (same_last.empty() || n > shared) same_last = s.key, shared = n;
  }
  if (!same_last.empty()) return same_last;
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& s : case_schema()) {
    // Compare both the full dotted name and, within the same table, the last part.
    std::size_t d = edit_distance(key, s.key);
    if (table_of(key) == table_of(s.key))
      d = std::min(d, edit_distance(key.substr(key.rfind('.') + 1), s.key.substr(s.key.rfind('.') + 1)));
    if (d < best_d) {
      best_d = d;
      best = s.key;
    }
  }
  // More edits than a third of the name is a guess, not a typo: no suggestion.
  return best_d <= std::max<std::size_t>(2, key.size() / 3) ? best : std::string();
}

}  // namespace sift::coupling
