#include "sift/coupling/sweep/sweep_plan.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <toml++/toml.h>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/error.hpp"
#include "sift/fnv1a.hpp"

namespace sift::coupling::sweep {

namespace {

namespace fs = std::filesystem;

// A value as TOML text for `--set`. Floats in shortest round-trip form (0.01, not
// 0.01000000000000000021), keeping a ".0" so that 2.0 stays a float.
std::string toml_text(const toml::node& node) {
  if (const auto* f = node.as_floating_point()) {
    std::string s = fmt::format("{}", f->get());
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // n: nan, inf stay as they are
    return s;
  }
  if (const auto* a = node.as_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < a->size(); ++i) s += (i ? ", " : "") + toml_text(*a->get(i));
    return s + "]";
  }
  std::ostringstream os;
  node.visit([&](const auto& n) { os << n; });
  return os.str();
}

int line_of(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

// Dotted keys may be written quoted ("dem.seed" = ...) or as TOML dotted keys / sub-tables
// (dem.seed = ..., [set.dem]); both flatten to the same "dem.seed".
void flatten_into(const toml::table& t, const std::string& prefix,
                  std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (node.is_table())
      flatten_into(*node.as_table(), key, out);
    else
      out.emplace_back(key, &node);
  }
}

// In the order of the file (toml++ tables iterate sorted by key): the axes' order sets the run
// order and names.
std::vector<std::pair<std::string, const toml::node*>> flatten(const toml::table& t) {
  std::vector<std::pair<std::string, const toml::node*>> out;
  flatten_into(t, "", out);
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    const auto &pa = a.second->source().begin, &pb = b.second->source().begin;
    return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
  });
  return out;
}

// A file-name-safe rendering of a value: 2.0 -> "2.0", "gauss" -> "gauss", [1, 2] -> "1_2".
// A value's part of a run's file names: its letters, digits and . - +, other runs of characters
// as one '_'. A long one (an array of output times) is cut to its first characters and a hash
// of the whole value: a name of 300 characters was longer than a file name may be, and the sweep
// stopped at its first run with a bare "File name too long".
std::string label_of(const std::string& toml_value) {
  std::string s;
  for (char ch : toml_value) {
    if (std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '+')
      s += ch;
    else if (!s.empty() && s.back() != '_' && ch != '"' && ch != '\'')
      s += '_';
  }
  while (!s.empty() && s.back() == '_') s.pop_back();
  constexpr std::size_t longest = 32, kept = 23;
  if (s.size() > longest) {
    Fnv1a hash;  // of the value as written
    hash.add(toml_value);
    const std::uint64_t h = hash.value();
    s = fmt::format("{}~{:08x}", s.substr(0, kept), static_cast<std::uint32_t>(h ^ (h >> 32)));
  }
  return s.empty() ? "x" : s;
}

// Longest run name: a file name holds 255 bytes, and the run's files add suffixes to it (the
// longest, NAME.ckpt.h5.tmp and NAME_report's lock, under 20).
constexpr std::size_t max_run_name = 200;

std::string last_segment(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

}  // namespace

Plan read_plan(const std::string& sweep_file, int threads_override) {
  Plan p;
  p.sweep_file = sweep_file;
  const toml::table root = parse_toml(read_text_file(sweep_file, "sweep file"), sweep_file);
  std::map<std::string, int> line_of_key;  // for errors in a run's case caused by a sweep value
  std::map<std::string, std::pair<std::string, int>> first;  // key -> its table and line
  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    if (key == "base") {
      if (!node.is_string())
        throw ConfigError(sweep_file, line_of(node), key, toml_text(node), "expected a string",
                          "the path of a case file, relative to the sweep file");
      fs::path base(node.as_string()->get());
      if (base.is_relative()) base = fs::path(sweep_file).parent_path() / base;
      if (!fs::is_regular_file(base))
        throw ConfigError(sweep_file, line_of(node), key, toml_text(node), "file not found",
                          fmt::format("an existing case file (looked for {})", base.string()));
      p.base = base.string();
    } else if (key == "threads_per_rank") {
      const auto v = node.value<std::int64_t>();
      if (!v || *v < 1 || *v > 256)
        throw ConfigError(sweep_file, line_of(node), key, toml_text(node), "out of range",
                          "an integer 1 ... 256");
      p.threads_per_rank = static_cast<int>(*v);
    } else if (key == "set" || key == "axes") {
      if (!node.is_table())
        throw ConfigError(sweep_file, line_of(node), key, toml_text(node), "expected a table",
                          fmt::format("[{}] with dotted case keys", key));
      for (const auto& [dotted, value] : flatten(*node.as_table())) {
        // An empty part ("" = [1, 2]) is no case key; --set would blame its own syntax.
        if (dotted.empty() || dotted.front() == '.' || dotted.back() == '.' ||
            dotted.find("..") != std::string::npos)
          throw ConfigError(sweep_file, line_of(*value), key + "." + dotted, "",
                            "an empty key", "dotted case keys, e.g. dem.seed");
        // Each key once over [set] and [axes]: otherwise one value silently wins.
        if (const auto it = first.find(dotted); it != first.end()) {
          std::pair<std::string, int> a = it->second, b{key, line_of(*value)};
          if (b.second < a.second) std::swap(a, b);
          throw ConfigError(sweep_file, b.second, dotted, "",
                            fmt::format("given in [{}] at line {} and again in [{}] at line {}",
                                        a.first, a.second, b.first, b.second),
                            "each key once, in [set] (fixed) or in [axes] (varied)");
        }
        first.emplace(dotted, std::make_pair(key, line_of(*value)));
        line_of_key[dotted] = line_of(*value);
        if (key == "set") {
          p.fixed.push_back(dotted + "=" + toml_text(*value));
          continue;
        }
        const toml::array* list = value->as_array();
        if (!list || list->empty())
          throw ConfigError(sweep_file, line_of(*value), "axes." + dotted, toml_text(*value),
                            "an axis needs a non-empty list of values", "[v1, v2, ...]");
        Axis a;
        a.key = dotted;
        a.line = line_of(*value);
        for (const auto& v : *list) {
          a.values.push_back(toml_text(v));
          const auto num = v.value<double>();
          a.numbers.push_back(num ? *num : std::numeric_limits<double>::quiet_NaN());
          // A value twice ([1, 1], [1.5, 1.50]) makes two identical runs: twice the work, and
          // two "seeds" that are one in the summary's error bars.
          const std::size_t k = a.values.size() - 1;
          for (std::size_t m = 0; m < k; ++m)
            if (num ? a.numbers[m] == *num : a.values[m] == a.values[k])
              throw ConfigError(sweep_file, line_of(v), "axes." + dotted, a.values[k],
                                fmt::format("value {} of the axis repeats value {}", k + 1, m + 1),
                                "each value once");
        }
        p.axes.push_back(std::move(a));
      }
    } else {
      throw ConfigError(sweep_file, line_of(node), key, toml_text(node), "unknown sweep key",
                        "base, threads_per_rank, [set], [axes]");
    }
  }
  if (p.base.empty())
    throw ConfigError(sweep_file, 0, "base", "", "missing", "base = \"path/to/case.toml\"");
  if (threads_override > 0) p.threads_per_rank = threads_override;
  for (std::size_t i = 0; i < p.axes.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (p.axes[i].key == p.axes[j].key)
        throw ConfigError(sweep_file, p.axes[i].line, "axes." + p.axes[i].key, "", "axis given twice",
                          "each key once");

  std::size_t n = 1;
  std::vector<std::string> sizes;
  for (const auto& a : p.axes) {
    n = a.values.size() > max_sweep_runs ? max_sweep_runs + 1 : std::min(n * a.values.size(), max_sweep_runs + 1);
    sizes.push_back(fmt::format("{} x {}", a.key, a.values.size()));
  }
  if (n > max_sweep_runs)
    throw ConfigError(sweep_file, p.axes.front().line, "axes", "",
                      fmt::format("more than {} runs ({})", max_sweep_runs, fmt::join(sizes, ", ")),
                      fmt::format("at most {} runs per sweep: fewer values, or several sweeps",
                                  max_sweep_runs));
  std::vector<std::size_t> at(p.axes.size(), 0);
  for (std::size_t k = 0; k < n; ++k) {
    Point pt;
    pt.index = k;
    pt.at = at;
    pt.overrides = p.fixed;
    pt.name = fmt::format("{:03d}", k);
    for (std::size_t i = 0; i < p.axes.size(); ++i) {
      pt.overrides.push_back(p.axes[i].key + "=" + p.axes[i].values[at[i]]);
      pt.name += fmt::format("-{}-{}", last_segment(p.axes[i].key), label_of(p.axes[i].values[at[i]]));
    }
    pt.overrides.push_back(fmt::format("dem.threads={}", p.threads_per_rank));
    if (pt.name.size() > max_run_name)
      throw ConfigError(sweep_file, p.axes.front().line, "axes", "",
                        fmt::format("run {} has a name of {} bytes ({}...), longer than a file "
                                    "name may be with the suffixes of its files",
                                    k, pt.name.size(), pt.name.substr(0, 60)),
                        fmt::format("run names of at most {} bytes: fewer axes in one sweep, or "
                                    "axis keys with shorter last segments",
                                    max_run_name));
    try {
      pt.resolved = read_case(p.base, pt.overrides);
    } catch (const ConfigError& e) {
      // Point at the sweep's own line when a sweep value caused it, else at the base case.
      const auto it = line_of_key.find(e.key());
      const bool ours = e.file() == "--set" && it != line_of_key.end();
      throw ConfigError(ours ? sweep_file : e.file(), ours ? it->second : e.line(), e.key(), e.value(),
                        fmt::format("{} (in run {} of {}: {})", e.problem(), pt.name, sweep_file,
                                    fmt::join(pt.overrides, " ")),
                        e.allowed());
    }
    p.points.push_back(std::move(pt));
    // odometer: the last axis varies fastest
    for (std::size_t i = p.axes.size(); i-- > 0;) {
      if (++at[i] < p.axes[i].values.size()) break;
      at[i] = 0;
    }
  }
  return p;
}

int abscissa_axis(const Plan& p) {
  for (std::size_t i = 0; i < p.axes.size(); ++i)
    if (p.axes[i].key == "dem.size_ratio") return static_cast<int>(i);
  for (std::size_t i = 0; i < p.axes.size(); ++i)
    if (p.axes[i].key != "dem.seed") return static_cast<int>(i);
  return -1;
}

int seed_axis(const Plan& p) {
  for (std::size_t i = 0; i < p.axes.size(); ++i)
    if (p.axes[i].key == "dem.seed") return static_cast<int>(i);
  return -1;
}

}  // namespace sift::coupling::sweep
