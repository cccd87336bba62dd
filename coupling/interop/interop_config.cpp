#include "sift/coupling/interop/interop_config.hpp"

#include <fmt/core.h>
#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/error.hpp"

namespace sift::coupling::interop {

namespace {

constexpr const char* interop_keys = "species, fixed_below, box, d_s, gravity, density, time_step";

struct Where {
  std::string file;
  int line = 0;
};

Where where_of(const toml::node& n, const std::string& file) {
  const int line = static_cast<int>(n.source().begin.line);
  return {line > 0 ? file : std::string("--set"), line};
}

std::string text_of(const toml::node& n) {
  std::ostringstream s;
  n.visit([&](auto&& v) { s << v; });
  return s.str();
}

double positive_number(const toml::node& n, const std::string& key, const std::string& file) {
  const auto v = n.value<double>();
  const Where w = where_of(n, file);
  if (!v) throw ConfigError(w.file, w.line, key, text_of(n), "not a number", "a number > 0");
  if (!(*v > 0.0) || !std::isfinite(*v))
    throw ConfigError(w.file, w.line, key, text_of(n), "out of range", "a number > 0");
  return *v;
}

long species_key(const std::string& k, const toml::node& n, const std::string& key,
                 const std::string& file) {
  char* end = nullptr;
  const long v = std::strtol(k.c_str(), &end, 10);
  if (k.empty() || *end != '\0') {
    const Where w = where_of(n, file);
    throw ConfigError(w.file, w.line, key + "." + k, "", "a file species must be an integer",
                      "\"1\" = ..., the MercuryDPM species index or LAMMPS atom type");
  }
  return v;
}

void read_table(const toml::table& t, InteropConfig& io, const std::string& file) {
  for (const auto& [k, node] : t) {
    const std::string key = "interop." + std::string(k.str());
    const Where w = where_of(node, file);
    if (k == "species") {
      const auto* tab = node.as_table();
      if (!tab)
        throw ConfigError(w.file, w.line, key, text_of(node), "must be a table",
                          "{ \"1\" = \"small\", \"2\" = \"large\", \"3\" = \"base\" }");
      for (const auto& [sk, sv] : *tab) {
        const long s = species_key(std::string(sk.str()), sv, key, file);
        const auto role = sv.value<std::string>();
        const Where ws = where_of(sv, file);
        if (role == "small")
          io.species[s] = small;
        else if (role == "large")
          io.species[s] = large;
        else if (role == "base")
          io.species[s] = base;
        else
          throw ConfigError(ws.file, ws.line, key + "." + std::string(sk.str()), text_of(sv),
                            "unknown role", "small | large | base");
      }
    } else if (k == "fixed_below") {
      const auto v = node.value<double>();
      if (!v) throw ConfigError(w.file, w.line, key, text_of(node), "not a number", "a height");
      io.fixed_below = *v;
    } else if (k == "box") {
      const auto* a = node.as_array();
      if (!a || a->size() != 2)
        throw ConfigError(w.file, w.line, key, text_of(node), "must be two lengths",
                          "[L_x, L_y], both > 0");
      io.length_x = positive_number(*a->get(0), key, file);
      io.length_y = positive_number(*a->get(1), key, file);
    } else if (k == "d_s") {
      io.d_s = positive_number(node, key, file);
    } else if (k == "gravity") {
      io.gravity = positive_number(node, key, file);
    } else if (k == "time_step") {
      io.time_step = positive_number(node, key, file);
    } else if (k == "density") {
      if (const auto* tab = node.as_table()) {
        for (const auto& [sk, sv] : *tab)
          io.density[species_key(std::string(sk.str()), sv, key, file)] =
              positive_number(sv, key + "." + std::string(sk.str()), file);
      } else {
        io.density[-1] = positive_number(node, key, file);
      }
    } else {
      throw ConfigError(w.file, w.line, key, "", "unknown key", interop_keys);
    }
  }
}

// The case part of the file: the text with the [interop] tables blanked line by line, so that the
// case reader's messages keep the file's line numbers.
std::string without_interop_tables(const std::string& text) {
  std::istringstream in(text);
  std::string out, line;
  bool inside = false;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line[first] == '[') {
      std::string name = line.substr(first + 1);
      if (!name.empty() && name[0] == '[') name = name.substr(1);
      const auto close = name.find(']');
      if (close != std::string::npos) {
        name = name.substr(0, close);
        const auto b = name.find_first_not_of(" \t"), e = name.find_last_not_of(" \t");
        name = b == std::string::npos ? "" : name.substr(b, e - b + 1);
        inside = name == "interop" || name.rfind("interop.", 0) == 0;
      }
    }
    out += inside ? "" : line;
    out += '\n';
  }
  return out;
}

// `--set interop.a.b=VALUE`: VALUE read as TOML, else as a string; placed at a.b.
void apply_override(toml::table& root, const std::string& set) {
  const auto eq = set.find('=');
  const std::string path = set.substr(0, eq),
                    value = eq == std::string::npos ? "" : set.substr(eq + 1);
  if (eq == std::string::npos)
    throw ConfigError("--set", 0, path, "", "missing '='", "--set interop.key=value");
  for (const char ch : set)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f)
      throw ConfigError("--set", 0, "interop." + path, value,
                        fmt::format("control character {} in --set",
                                    quote_for_message(std::string(1, ch))),
                        "--set interop.key=value on one line, without control characters");
  toml::table parsed;
  try {
    parsed = parse_toml("v = " + value, "--set");  // size and nesting checked before toml++
  } catch (const ConfigError&) {
    parsed = toml::table{{"v", value}};
  }
  toml::table* t = &root;
  std::size_t start = 0;
  std::string part;
  for (;;) {
    const auto dot = path.find('.', start);
    part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (dot == std::string::npos) break;
    if (!t->contains(part)) t->insert(part, toml::table{});
    t = (*t)[part].as_table();
    if (!t) throw ConfigError("--set", 0, path, value, "not a table in the config", interop_keys);
    start = dot + 1;
  }
  parsed["v"].node()->visit([&](auto&& n) { t->insert_or_assign(part, n); });
}

}  // namespace

Format parse_format(const std::string& name) {
  if (name == "mercurydpm") return Format::mercurydpm;
  if (name == "lammps") return Format::lammps;
  if (name == "liggghts") return Format::liggghts;
  throw ConfigError("--from", 0, "--from", name, "unknown format",
                    "mercurydpm | lammps | liggghts");
}

std::string format_name(Format f) {
  switch (f) {
    case Format::mercurydpm:
      return "mercurydpm";
    case Format::lammps:
      return "lammps";
    case Format::liggghts:
      return "liggghts";
  }
  return "?";
}

double InteropConfig::density_of(long file_species) const {
  if (auto it = density.find(file_species); it != density.end()) return it->second;
  if (auto it = density.find(-1); it != density.end()) return it->second;
  return 6.0 / std::numbers::pi;  // a particle of diameter 1 has mass 1: sift's scaled units
}

double InteropConfig::time_scale() const { return 1.0 / std::sqrt(d_s / gravity); }

double InteropConfig::mass_scale() const {
  // The small species' density sets the mass unit; the first file species mapped to small.
  double rho = density_of(-1);
  for (const auto& [s, role] : species)
    if (role == small) {
      rho = density_of(s);
      break;
    }
  return 1.0 / (rho * std::numbers::pi * d_s * d_s * d_s / 6.0);
}

InteropSetup read_interop_setup(const std::string& path, const std::vector<std::string>& sets) {
  std::string text;
  if (!path.empty()) text = read_text_file(path, "config file");
  const std::string name = path.empty() ? "--config" : path;
  const toml::table root = parse_toml(text, name);
  std::vector<std::string> case_sets;
  toml::table overrides;
  for (const auto& s : sets) {
    if (s.rfind("interop.", 0) == 0)
      apply_override(overrides, s.substr(8));
    else
      case_sets.push_back(s);
  }
  InteropSetup out;
  out.c = read_foreign_case_text(without_interop_tables(text), name, case_sets);
  // Files in SI when the case is: the case's [dem.units] are the files' units unless the
  // [interop] table says otherwise.
  if (out.c.units.si) {
    out.io.d_s = out.c.units.d_s;
    out.io.gravity = out.c.units.gravity;
    out.io.density[-1] = out.c.units.density;
  }
  out.io.source = name;
  if (const auto* t = root["interop"].as_table())
    read_table(*t, out.io, name);
  else if (root.contains("interop"))
    throw ConfigError(name, static_cast<int>(root["interop"].node()->source().begin.line),
                      "interop", "", "must be a table",
                      "[interop] with " + std::string(interop_keys));
  read_table(overrides, out.io, name);
  return out;
}

}  // namespace sift::coupling::interop
