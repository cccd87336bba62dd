#include "sift/coupling/case/case_schema.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <limits>
#include <sstream>
#include <toml++/toml.h>

#include "sift/error.hpp"

namespace sift::coupling {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// An interval of allowed values, open or closed at each end.
struct Bound {
  double lo = -inf, hi = inf;
  bool lo_open = false, hi_open = false;

  bool contains(double v) const {
    if (!(v == v)) return false;  // NaN
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return true;
  }
  std::string text() const {
    if (lo == -inf && hi == inf) return "any finite number";
    if (hi == inf) return fmt::format("{} {}", lo_open ? ">" : ">=", lo);
    if (lo == -inf) return fmt::format("{} {}", hi_open ? "<" : "<=", hi);
    return fmt::format("{}{}, {}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
  }
  // The same interval with both ends multiplied by f > 0 (a bound in another unit).
  Bound times(double f) const { return {lo * f, hi * f, lo_open, hi_open}; }
};
Bound positive() { return {0, inf, true, false}; }
Bound non_negative() { return {0, inf, false, false}; }
Bound closed(double lo, double hi) { return {lo, hi, false, false}; }
Bound open_closed(double lo, double hi) { return {lo, hi, true, false}; }
Bound open(double lo, double hi) { return {lo, hi, true, true}; }

std::string unit_text(Dim dim, const std::string& scaled, const std::string& si) {
  if (dim == Dim::none) return scaled;
  return fmt::format("{} ({} in SI cases)", scaled, si);
}

const char* scaled_unit(Dim dim) {
  switch (dim) {
    case Dim::none: return "";
    case Dim::length: return "d_s";
    case Dim::time: return "sqrt(d_s/g)";
    case Dim::velocity: return "sqrt(g d_s)";
    case Dim::diffusivity: return "d_s sqrt(g d_s)";
  }
  return "";
}

const char* si_unit(Dim dim) {
  switch (dim) {
    case Dim::none: return "";
    case Dim::length: return "m";
    case Dim::time: return "s";
    case Dim::velocity: return "m/s";
    case Dim::diffusivity: return "m^2/s";
  }
  return "";
}

std::string dim_unit(Dim dim) { return unit_text(dim, scaled_unit(dim), si_unit(dim)); }

// A TOML basic string.
std::string quoted(const std::string& v) {
  std::string r = "\"";
  for (char ch : v) {
    if (ch == '"' || ch == '\\') r += '\\';
    if (static_cast<unsigned char>(ch) < 0x20) {
      r += fmt::format("\\u{:04x}", static_cast<int>(ch));
      continue;
    }
    r += ch;
  }
  return r + "\"";
}

std::string number_text(double v) {
  if (v == inf) return "inf";
  // Shortest text that reads back to the same double, always with a '.' or exponent so TOML
  // reads it back as a float.
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "a list";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date or time";
  }
}

[[noreturn]] void fail(const std::string& key, const SourceRef& src, const toml::node& node,
                       const std::string& problem, const std::string& allowed) {
  throw ConfigError(src.file, src.line, key, node_text(node), problem, allowed);
}

double read_number(const std::string& key, const std::string& allowed, const toml::node& node,
                   const SourceRef& src) {
  if (auto v = node.value_exact<double>()) return *v;
  if (auto v = node.value_exact<std::int64_t>()) return static_cast<double>(*v);
  fail(key, src, node, fmt::format("expected a number, got {}", type_name(node)), allowed);
}

using NumberRef = std::function<double&(Case&)>;
using BoolRef = std::function<bool&(Case&)>;
using ListRef = std::function<std::vector<double>&(Case&)>;
using StringRef = std::function<std::string&(Case&)>;

KeySpec number(std::string key, Dim dim, NumberRef ref, Bound bound, std::string doc) {
  KeySpec s;
  s.key = std::move(key);
  s.type = "number";
  s.allowed = bound.text();
  if (dim != Dim::none && std::isfinite(bound.hi)) s.allowed += " (scaled units)";
  s.unit = dim_unit(dim);
  s.doc = std::move(doc);
  s.set = [ref, bound, dim, key = s.key, allowed = s.allowed](
              Case& c, const toml::node& node, const SourceRef& src) {
    const double v = read_number(key, allowed, node, src);
    // Bounds of dimensional keys are in scaled units (d_s, sqrt(d_s/g)), whatever the case's.
    const double scaled = c.units.to_scaled(v, dim);
    if (!bound.contains(scaled) || !std::isfinite(v)) {
      // In an SI case say what the value is in scaled units and what the bound is in SI, so
      // that a value written in d_s (skin = 0.25) is recognised as metres.
      if (c.units.si && dim != Dim::none && std::isfinite(v))
        fail(key, src, node,
             fmt::format("out of range: {:.6g} {} is {:.4g} {}", v, si_unit(dim), scaled,
                         scaled_unit(dim)),
             fmt::format("{} {}, that is {} {} in this case", bound.text(), scaled_unit(dim),
                         bound.times(c.units.scale(dim)).text(), si_unit(dim)));
      fail(key, src, node, "out of range", allowed);
    }
    ref(c) = scaled;
  };
  s.get = [ref, dim](const Case& c) {
    return number_text(c.units.to_user(ref(const_cast<Case&>(c)), dim));
  };
  return s;
}

template <class Int>
KeySpec integer(std::string key, std::function<Int&(Case&)> ref, long long lo, long long hi,
                std::string doc) {
  KeySpec s;
  s.key = std::move(key);
  s.type = "integer";
  s.allowed = fmt::format("[{}, {}]", lo, hi);
  s.doc = std::move(doc);
  s.set = [ref, lo, hi, key = s.key, allowed = s.allowed](Case& c, const toml::node& node,
                                                               const SourceRef& src) {
    auto v = node.value_exact<std::int64_t>();
    if (!v) fail(key, src, node, "expected an integer", allowed);
    if (*v > hi) fail(key, src, node, fmt::format("out of range (at most {})", hi), allowed);
    if (*v < lo) fail(key, src, node, "out of range", allowed);
    ref(c) = static_cast<Int>(*v);
  };
  s.get = [ref](const Case& c) { return fmt::format("{}", ref(const_cast<Case&>(c))); };
  return s;
}

KeySpec boolean(std::string key, BoolRef ref, std::string doc) {
  KeySpec s;
  s.key = std::move(key);
  s.type = "boolean";
  s.allowed = "true | false";
  s.doc = std::move(doc);
  s.set = [ref, key = s.key](Case& c, const toml::node& node, const SourceRef& src) {
    auto v = node.value_exact<bool>();
    if (!v) fail(key, src, node, "expected a boolean", "true | false");
    ref(c) = *v;
  };
  s.get = [ref](const Case& c) { return ref(const_cast<Case&>(c)) ? "true" : "false"; };
  return s;
}

template <class E>
KeySpec choice(std::string key, std::function<E&(Case&)> ref,
               std::vector<std::pair<std::string, E>> options, std::string doc) {
  KeySpec s;
  s.key = std::move(key);
  s.type = "string";
  std::vector<std::string> names;
  for (auto& o : options) names.push_back("\"" + o.first + "\"");
  s.allowed = fmt::format("{}", fmt::join(names, " | "));
  s.doc = std::move(doc);
  s.set = [ref, options, key = s.key, allowed = s.allowed](Case& c, const toml::node& node,
                                                                const SourceRef& src) {
    auto v = node.value_exact<std::string>();
    if (!v) fail(key, src, node, "expected a string", allowed);
    for (auto& o : options) {
      if (o.first == *v) {
        ref(c) = o.second;
        return;
      }
    }
    fail(key, src, node, "unknown value", allowed);
  };
  s.get = [ref, options](const Case& c) {
    const E e = ref(const_cast<Case&>(c));
    for (auto& o : options)
      if (o.second == e) return "\"" + o.first + "\"";
    return std::string("\"?\"");
  };
  return s;
}

KeySpec number_list(std::string key, Dim dim, ListRef ref, Bound bound, std::string doc) {
  KeySpec s;
  s.key = std::move(key);
  s.type = "list of numbers";
  s.allowed = "ascending, each " + bound.text();
  s.unit = dim_unit(dim);
  s.doc = std::move(doc);
  s.set = [ref, bound, dim, key = s.key, allowed = s.allowed](
              Case& c, const toml::node& node, const SourceRef& src) {
    const auto* arr = node.as_array();
    if (!arr) fail(key, src, node, "expected a list of numbers", allowed);
    std::vector<double> out;
    for (const auto& el : *arr) {
      const double v = read_number(key, allowed, el, src);
      if (!bound.contains(v)) fail(key, src, node, fmt::format("element {} out of range", v), allowed);
      if (!out.empty() && c.units.to_scaled(v, dim) <= out.back())
        fail(key, src, node, "not strictly ascending", allowed);
      out.push_back(c.units.to_scaled(v, dim));
    }
    ref(c) = std::move(out);
  };
  s.get = [ref, dim](const Case& c) {
    std::vector<std::string> parts;
    for (double v : ref(const_cast<Case&>(c))) parts.push_back(number_text(c.units.to_user(v, dim)));
    return fmt::format("[{}]", fmt::join(parts, ", "));
  };
  return s;
}

KeySpec string_key(std::string key, StringRef ref, std::string allowed, std::string doc) {
  KeySpec s;
  s.key = std::move(key);
  s.type = "string";
  s.allowed = std::move(allowed);
  s.doc = std::move(doc);
  s.set = [ref, key = s.key, allowed = s.allowed](Case& c, const toml::node& node,
                                                       const SourceRef& src) {
    auto v = node.value_exact<std::string>();
    if (!v) fail(key, src, node, "expected a string", allowed);
    ref(c) = *v;
  };
  s.get = [ref](const Case& c) { return quoted(ref(const_cast<Case&>(c))); };
  return s;
}

// dem.time_step: a number, or a rule "tc/N" that follows dem.contact_time.
KeySpec time_step_key() {
  KeySpec s;
  s.key = "dem.time_step";
  s.type = "number or string";
  s.allowed = "> 0, or \"tc/N\" with N >= 10";
  s.unit = dim_unit(Dim::time);
  s.doc = "integration time step; \"tc/50\" means contact_time/50";
  s.default_override = "\"tc/50\"";
  s.set = [allowed = s.allowed](Case& c, const toml::node& node, const SourceRef& src) {
    const std::string key = "dem.time_step";
    if (auto str = node.value_exact<std::string>()) {
      const std::string& r = *str;
      double n = 0;
      char* end = nullptr;
      if (r.rfind("tc/", 0) == 0) n = std::strtod(r.c_str() + 3, &end);
      if (!end || end == r.c_str() + 3 || *end != '\0' || !(n > 0) || !std::isfinite(n))
        fail(key, src, node, "not a rule of the form tc/N with a finite N > 0", allowed);
      c.time_step_rule = r;
      return;
    }
    const double v = read_number(key, allowed, node, src);
    if (!(v > 0) || !std::isfinite(v)) fail(key, src, node, "out of range", allowed);
    c.time_step_rule.clear();
    c.dem.time_step = c.units.to_scaled(v, Dim::time);
  };
  s.get = [](const Case& c) {
    if (!c.time_step_rule.empty()) return "\"" + c.time_step_rule + "\"";
    return number_text(c.units.to_user(c.dem.time_step, Dim::time));
  };
  return s;
}

// cg.steady_window = [t0, t1]
KeySpec steady_window_key() {
  KeySpec s;
  s.key = "cg.steady_window";
  s.type = "[number, number]";
  s.allowed = "[t0, t1] with 0 <= t0 < t1";
  s.unit = dim_unit(Dim::time);
  s.doc = "time window averaged as the steady state";
  s.set = [allowed = s.allowed](Case& c, const toml::node& node, const SourceRef& src) {
    const std::string key = "cg.steady_window";
    const auto* arr = node.as_array();
    if (!arr || arr->size() != 2) fail(key, src, node, "expected two numbers [t0, t1]", allowed);
    const double t0 = read_number(key, allowed, *arr->get(0), src);
    const double t1 = read_number(key, allowed, *arr->get(1), src);
    if (!(t0 >= 0) || !(t1 > t0) || !std::isfinite(t1)) fail(key, src, node, "out of range", allowed);
    c.cg.steady_t0 = c.units.to_scaled(t0, Dim::time);
    c.cg.steady_t1 = c.units.to_scaled(t1, Dim::time);
  };
  s.get = [](const Case& c) {
    return fmt::format("[{}, {}]", number_text(c.units.to_user(c.cg.steady_t0, Dim::time)),
                       number_text(c.units.to_user(c.cg.steady_t1, Dim::time)));
  };
  return s;
}

std::vector<KeySpec> build_schema() {
  using continuum::InitialKind;
  using continuum::Integrator;
  using continuum::Scheme;
  std::vector<KeySpec> k;

  // [dem.units] first: the other keys convert with it.
  k.push_back(number("dem.units.d_s", Dim::none, [](Case& c) -> double& { return c.units.d_s; },
                     positive(), "small-particle diameter [m]; [dem.units] present = SI case"));
  k.back().unit = "m";
  k.push_back(number("dem.units.density", Dim::none,
                     [](Case& c) -> double& { return c.units.density; }, positive(),
                     "particle density [kg/m^3]"));
  k.back().unit = "kg/m^3";
  k.push_back(number("dem.units.gravity", Dim::none,
                     [](Case& c) -> double& { return c.units.gravity; }, positive(),
                     "gravitational acceleration |g| [m/s^2]"));
  k.back().unit = "m/s^2";

  k.push_back(integer<int>("dem.n_small", [](Case& c) -> int& { return c.dem.n_small; }, 0, 10000000,
                      "number of flowing small particles"));
  k.push_back(integer<int>("dem.n_large", [](Case& c) -> int& { return c.dem.n_large; }, 0, 10000000,
                      "number of flowing large particles"));
  k.back().default_override = "n_small / size_ratio^3 (equal volumes)";
  k.push_back(number("dem.size_ratio", Dim::none, [](Case& c) -> double& { return c.dem.size_ratio; },
                     closed(1, 10), "d_l / d_s"));
  k.push_back(number("dem.length", Dim::length, [](Case& c) -> double& { return c.dem.length; },
                     positive(), "periodic box length L_x (downslope)"));
  k.push_back(number("dem.width", Dim::length, [](Case& c) -> double& { return c.dem.width; },
                     positive(), "periodic box width L_y (cross-slope)"));
  k.push_back(number("dem.angle", Dim::none, [](Case& c) -> double& { return c.dem.angle_deg; },
                     open(0, 90), "inclination theta [degrees]"));
  k.back().unit = "degrees";
  k.push_back(number("dem.contact_time", Dim::time,
                     [](Case& c) -> double& { return c.dem.contact_time; }, positive(),
                     "contact duration t_c of every pair"));
  k.push_back(number("dem.restitution", Dim::none,
                     [](Case& c) -> double& { return c.dem.restitution; }, open_closed(0, 1),
                     "normal coefficient of restitution r_c of every pair"));
  k.push_back(number("dem.friction", Dim::none, [](Case& c) -> double& { return c.dem.friction; },
                     non_negative(), "Coulomb friction coefficient mu"));
  k.push_back(time_step_key());
  k.push_back(number("dem.t_end", Dim::time, [](Case& c) -> double& { return c.dem.t_end; },
                     positive(), "simulated time"));
  k.push_back(integer<std::uint64_t>("dem.seed", [](Case& c) -> std::uint64_t& { return c.dem.seed; },
                      0, std::numeric_limits<std::int32_t>::max(),
                      "random seed of base and initial packing"));
  k.push_back(integer<int>("dem.threads", [](Case& c) -> int& { return c.dem.threads; }, 1, 256,
                      "OpenMP threads (--threads overrides)"));
  k.push_back(choice<DemEngine>("dem.engine", [](Case& c) -> DemEngine& { return c.engine; },
                                {{"sift", DemEngine::sift}, {"lammps", DemEngine::lammps}},
                                "the DEM engine: sift's own, or LAMMPS (lmp, under mpirun with "
                                "`sift run --ranks R`) on the same scene and contact law "
                                "(docs/engines.md)"));
  k.push_back(number("dem.tangential_stiffness_ratio", Dim::none,
                     [](Case& c) -> double& { return c.dem.tangential_stiffness_ratio; },
                     non_negative(), "k_t / k_n"));
  k.push_back(number("dem.tangential_damping_ratio", Dim::none,
                     [](Case& c) -> double& { return c.dem.tangential_damping_ratio; },
                     non_negative(), "gamma_t / gamma_n"));
  k.push_back(choice<dem::LeverArm>(
      "dem.lever_arm", [](Case& c) -> dem::LeverArm& { return c.dem.lever_arm; },
      {{"contact", dem::LeverArm::contact_point}, {"lammps", dem::LeverArm::lammps}},
      "where the tangential force acts: \"contact\" at the middle of the overlap (a - delta/2 "
      "in the surface velocity and the torque, DESIGN §2), \"lammps\" as LAMMPS (full radius in "
      "the surface velocity; the engine's own with dem.engine = \"lammps\"), for cross-checks"));
  k.push_back(number("dem.skin", Dim::length, [](Case& c) -> double& { return c.dem.skin; },
                     open_closed(0, 2), "Verlet-list skin; with dem.adaptive_skin the largest"));
  k.push_back(boolean("dem.adaptive_skin", [](Case& c) -> bool& { return c.dem.adaptive_skin; },
                      "sift's engine picks each list build's skin for the cheapest step, between "
                      "dem.skin/10 and dem.skin, from how long the last list lasted (docs/dem.md); "
                      "false: always dem.skin (LAMMPS: always false)"));
  k.push_back(number("dem.base_coverage", Dim::none,
                     [](Case& c) -> double& { return c.dem.base_coverage; }, open_closed(0, 1),
                     "base particles placed, as a fraction of the random-sequential-addition limit"));
  k.push_back(integer<int>("dem.base_layers", [](Case& c) -> int& { return c.dem.base_layers; }, 1, 10,
                      "layers of fixed base particles (1: monolayer on z = 0)"));
  k.push_back(number("dem.fill_fraction", Dim::none,
                     [](Case& c) -> double& { return c.dem.fill_fraction; }, open_closed(0, 0.35),
                     "solid fraction of the initial loose random packing (random sequential "
                     "addition jams near 0.38)"));
  k.push_back(number("dem.settle_speed", Dim::velocity,
                     [](Case& c) -> double& { return c.dem.settle_speed; }, non_negative(),
                     "settling before t = 0: the loose packing settles under the normal component "
                     "of gravity with every speed capped at this, until at rest (0: none, the flow "
                     "starts from the loose packing falling)"));
  k.push_back(number("dem.settle_max_time", Dim::time,
                     [](Case& c) -> double& { return c.dem.settle_max_time; }, positive(),
                     "longest settling phase (not counted in t)"));
  k.push_back(boolean("dem.allow_large_time_step",
                      [](Case& c) -> bool& { return c.dem.allow_large_time_step; },
                      "permit a time step past the guards: time_step > contact_time/10, or one "
                      "unstable for a dense packing's damped contact modes (docs/dem.md)"));

  k.push_back(choice<cg::KernelKind>("cg.kernel", [](Case& c) -> cg::KernelKind& { return c.cg.kernel; },
                                 {{"lucy", cg::KernelKind::lucy},
                                  {"gauss", cg::KernelKind::gauss},
                                  {"heaviside", cg::KernelKind::heaviside}},
                                 "coarse-graining kernel"));
  k.push_back(number("cg.width", Dim::length, [](Case& c) -> double& { return c.cg.width; },
                     positive(), "kernel width w (Lucy cutoff 2w, Gauss cutoff 3w)"));
  k.push_back(choice<cg::StressSplit>("cg.split", [](Case& c) -> cg::StressSplit& { return c.cg.split; },
                                  {{"branch", cg::StressSplit::branch}, {"equal", cg::StressSplit::equal}},
                                  "interspecies contact stress split"));
  k.push_back(number("cg.dz", Dim::length, [](Case& c) -> double& { return c.cg.dz; }, positive(),
                     "profile spacing"));
  k.push_back(number("cg.sample_interval", Dim::time,
                     [](Case& c) -> double& { return c.cg.sample_interval; }, positive(),
                     "time between coarse-graining samples"));
  k.push_back(integer<int>("cg.blocks", [](Case& c) -> int& { return c.cg.blocks; }, 2, 1000,
                           "time blocks per window for the standard errors (block averaging)"));
  k.push_back(integer<int>("cg.threads", [](Case& c) -> int& { return c.cg.threads; }, 1, 256,
                           "threads of the coarse-graining of one sample"));
  k.push_back(steady_window_key());
  k.push_back(number("cg.windows.start", Dim::time,
                     [](Case& c) -> double& { return c.cg.windows.start; }, non_negative(),
                     "start of the first transient window"));
  k.push_back(number("cg.windows.stop", Dim::time,
                     [](Case& c) -> double& { return c.cg.windows.stop; }, non_negative(),
                     "start of the last transient window"));
  k.push_back(number("cg.windows.length", Dim::time,
                     [](Case& c) -> double& { return c.cg.windows.length; }, positive(),
                     "length of each transient window [t, t + length]; windows start every length"));

  // In sift run, q, D, h and the initial profile come from the DEM unless the case gives them
  // (DESIGN §6): their defaults are sift pde's only, so a resolved case text writes them only
  // where given (default_by_subcommand).
  auto from_dem_in_run = [&](const char* pde_default, const char* in_run) {
    k.back().default_override = fmt::format("{} in sift pde; in sift run {}", pde_default, in_run);
    k.back().default_by_subcommand = true;
  };
  k.push_back(number("pde.q", Dim::velocity, [](Case& c) -> double& { return c.pde.q; },
                     non_negative(),
                     "segregation rate q (given in `sift run`: the verdict's PDE uses it instead "
                     "of the DEM's q by verify.q_route)"));
  from_dem_in_run("1.0", "the DEM's, by verify.q_route");
  k.push_back(number("pde.diffusivity", Dim::diffusivity,
                     [](Case& c) -> double& { return c.pde.D; }, non_negative(),
                     "diffusivity D (0: hyperbolic Gray-Thornton limit; given in `sift run`: used "
                     "instead of the fitted D)"));
  from_dem_in_run("0.0", "the PDE fit's D");
  k.push_back(number("pde.depth", Dim::length, [](Case& c) -> double& { return c.pde.h; },
                     positive(),
                     "flow depth h (given in `sift run`: the seeded PDE's depth instead of the "
                     "DEM's; profiles are compared at equal z/h)"));
  from_dem_in_run("1.0", "the DEM flow's measured depth");
  k.push_back(string_key("pde.q_file", [](Case& c) -> std::string& { return c.pde_q_file; },
                         "a file of two columns z q(z), z covering [0, depth]",
                         "optional q(z) profile (replaces pde.q)"));
  k.push_back(string_key("pde.diffusivity_file",
                         [](Case& c) -> std::string& { return c.pde_D_file; },
                         "a file of two columns z D(z), z covering [0, depth]",
                         "optional D(z) profile (replaces pde.diffusivity)"));
  k.push_back(integer<int>("pde.cells", [](Case& c) -> int& { return c.pde.cells; }, 3, 1000000,
                      "finite-volume cells"));
  k.back().default_override = "200 in sift pde, 100 in sift run (the comparison grid)";
  k.back().default_by_subcommand = true;
  k.push_back(number("pde.t_end", Dim::time, [](Case& c) -> double& { return c.pde.t_end; },
                     positive(), "end time of `sift pde`"));
  k.push_back(number_list("pde.output_times", Dim::time,
                          [](Case& c) -> std::vector<double>& { return c.pde.output_times; },
                          open_closed(0, inf), "output times (empty: ten equal steps to t_end)"));
  k.push_back(choice<Scheme>("pde.scheme", [](Case& c) -> Scheme& { return c.pde.scheme; },
                             {{"muscl", Scheme::godunov_muscl},
                              {"weno3", Scheme::godunov_weno3},
                              {"first-order", Scheme::godunov_first_order},
                              {"central", Scheme::central},
                              {"central4", Scheme::central4}},
                             "segregation flux: Godunov with MUSCL, WENO3 or no reconstruction; "
                             "central or fourth-order central4 (unlimited, for smooth diffusive "
                             "cases; central4 with pde.integrator cvode)"));
  k.push_back(choice<continuum::Limiter>(
      "pde.limiter", [](Case& c) -> continuum::Limiter& { return c.pde.limiter; },
      {{"mc", continuum::Limiter::mc},
       {"van-leer", continuum::Limiter::van_leer},
       {"minmod", continuum::Limiter::minmod}},
      "slope limiter of the MUSCL reconstruction"));
  k.push_back(choice<Integrator>("pde.integrator",
                                 [](Case& c) -> Integrator& { return c.pde.integrator; },
                                 {{"auto", Integrator::automatic},
                                  {"cvode", Integrator::cvode},
                                  {"arkode", Integrator::arkode},
                                  {"erk", Integrator::erk}},
                                 "time integrator: auto (cvode when the cell Peclet number "
                                 "q dz / D <= pde.peclet_switch, arkode IMEX above, explicit SSP "
                                 "Runge-Kutta when D = 0), or forced"));
  k.push_back(number("pde.cfl", Dim::none, [](Case& c) -> double& { return c.pde.cfl; },
                     open_closed(0, 1), "CFL number of the explicit (erk) integrator"));
  k.push_back(number("pde.peclet_switch", Dim::none,
                     [](Case& c) -> double& { return c.pde.peclet_switch; }, positive(),
                     "cell Peclet number above which auto picks arkode over cvode"));
  k.push_back(number("pde.rtol", Dim::none, [](Case& c) -> double& { return c.pde.rtol; },
                     open(0, 1), "relative tolerance of the time integrator"));
  // phi is a fraction in [0, 1]: an absolute error much below round-off of 1 cannot be met
  // (atol = 1e-16 failed with CV_TOO_MUCH_ACC on two of three cases, exit 3 after sift run's
  // whole DEM; 1e-14 passed with every rtol from 1e-8 to 1e-15).
  k.push_back(number("pde.atol", Dim::none, [](Case& c) -> double& { return c.pde.atol; },
                     Bound{1e-14, inf, false, false},
                     "absolute tolerance of the time integrator (of phi, a fraction)"));
  k.push_back(choice<InitialKind>(
      "pde.initial.kind", [](Case& c) -> InitialKind& { return c.pde.initial.kind; },
      {{"uniform", InitialKind::uniform},
       {"inverse", InitialKind::inverse},
       {"normal", InitialKind::normal},
       {"profile", InitialKind::profile}},
      "initial phi_l: uniform, inverse (small on top), normal (large on top), profile (file); "
      "given in `sift run`, the seeded PDE starts from it instead of the DEM's profile at t_e"));
  from_dem_in_run("\"uniform\"", "the DEM's profile at t_e");
  k.push_back(number("pde.initial.phi_large", Dim::none,
                     [](Case& c) -> double& { return c.pde.initial.phi_large; }, closed(0, 1),
                     "mean large fraction of the initial state"));
  from_dem_in_run("0.5", "the DEM's profile at t_e");
  k.push_back(string_key("pde.initial.file",
                         [](Case& c) -> std::string& { return c.pde_initial_file; },
                         "a file of two columns z phi_l, phi_l in [0, 1]",
                         "initial profile for kind = \"profile\" (relative to the case file)"));

  k.push_back(number("output.frames_interval", Dim::time,
                     [](Case& c) -> double& { return c.output.frames_interval; }, non_negative(),
                     "simulated time between particle snapshots (0: none)"));
  k.push_back(boolean("output.contacts", [](Case& c) -> bool& { return c.output.contacts; },
                      "store the contacts with each snapshot"));
  k.push_back(number("output.checkpoint_interval", Dim::none,
                     [](Case& c) -> double& { return c.output.checkpoint_interval; }, positive(),
                     "wall-clock seconds between checkpoints"));
  k.back().unit = "s (wall clock)";

  k.push_back(number("limits.max_particles", Dim::none,
                     [](Case& c) -> double& { return c.limits.max_particles; }, positive(),
                     "refuse a scene of more particles (flowing + estimated base)"));
  k.push_back(number("limits.max_particle_steps", Dim::none,
                     [](Case& c) -> double& { return c.limits.max_particle_steps; }, positive(),
                     "refuse a run of more particle-steps (particles x t_end / time_step)"));
  k.push_back(number("limits.max_profile_values", Dim::none,
                     [](Case& c) -> double& { return c.limits.max_profile_values; }, positive(),
                     "refuse a coarse-graining that holds more values in memory (8 bytes each: "
                     "windows x profile nodes x (156 cg.blocks + 230), and the overlap record)"));
  k.push_back(number("limits.max_pde_cell_steps", Dim::none,
                     [](Case& c) -> double& { return c.limits.max_pde_cell_steps; }, positive(),
                     "refuse a sift pde solve whose explicit integrator would take more cells x "
                     "steps (pde.cells x pde.t_end / its CFL step)"));
  k.push_back(number("limits.max_cg_kernel_terms", Dim::none,
                     [](Case& c) -> double& { return c.limits.max_cg_kernel_terms; }, positive(),
                     "refuse a run whose coarse-graining evaluates more kernel terms over all its "
                     "samples (each sample: its points x the 2 cutoff / cg.dz nodes of their "
                     "support, or the binned equivalent; about 2.6 ns each, 1e13 is about 7 h)"));

  k.push_back(number("verify.l1_max", Dim::none, [](Case& c) -> double& { return c.verify.l1_max; },
                     positive(), "largest window-mean L1 distance of DEM and PDE phi_l profiles"));
  k.push_back(number("verify.com_max", Dim::none,
                     [](Case& c) -> double& { return c.verify.com_max; }, positive(),
                     "largest centre-of-mass difference of the large particles, in units of h"));
  k.push_back(boolean("verify.require_rise",
                      [](Case& c) -> bool& { return c.verify.require_rise; },
                      "fail unless the large particles rise"));
  k.push_back(number("verify.rise_max", Dim::none,
                     [](Case& c) -> double& { return c.verify.rise_max; }, positive(),
                     "largest relative error of the PDE's rise of the large centre of mass "
                     "(from t_e to the end) against the DEM's"));
  k.push_back(choice<VerifyParams::QRoute>(
      "verify.q_route", [](Case& c) -> VerifyParams::QRoute& { return c.verify.q_route; },
      {{"eq9", VerifyParams::QRoute::eq9},
       {"wrel", VerifyParams::QRoute::wrel},
       {"com", VerifyParams::QRoute::com},
       {"pde_fit", VerifyParams::QRoute::pde_fit}},
      "which measured q seeds the PDE of the verdict: eq. 9 (B g cos(theta) / c), the relative "
      "velocity w_l - w, the initial centre-of-mass slope, or the PDE least-squares fit"));
  return k;
}

}  // namespace

std::string node_text(const toml::node& node) {
  std::ostringstream os;
  node.visit([&](const auto& n) { os << n; });
  std::string s = os.str();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

const std::vector<KeySpec>& case_schema() {
  static const std::vector<KeySpec> schema = build_schema();
  return schema;
}

const KeySpec* find_key(const std::string& dotted) {
  for (const auto& s : case_schema())
    if (s.key == dotted) return &s;
  return nullptr;
}

}  // namespace sift::coupling
