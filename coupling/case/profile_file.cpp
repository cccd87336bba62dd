#include "sift/coupling/case/profile_file.hpp"

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include "sift/error.hpp"

namespace sift::coupling {

namespace {

namespace fs = std::filesystem;

constexpr const char* two_columns = "two finite numbers per line: z value ('#' starts a comment)";

// A whole token as a finite number (no "nan", "inf", overflow or trailing text).
bool finite_number(std::string_view w, double& v) {
  const char* b = w.data() + (!w.empty() && w[0] == '+' ? 1 : 0);
  const char* e = w.data() + w.size();
  if (b == e) return false;
  const auto [p, ec] = std::from_chars(b, e, v);
  return ec == std::errc() && p == e && std::isfinite(v);
}

}  // namespace

continuum::Profile parse_profile_text(std::string_view text, const std::string& file,
                                      const std::string& key, const Units& units,
                                      const ProfileSpec& spec) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // UTF-8 byte-order mark
  continuum::Profile prof;
  int n = 0;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t nl = text.find('\n', at);
    std::string_view line = text.substr(at, nl == std::string_view::npos ? text.size() - at : nl - at);
    at = nl == std::string_view::npos ? text.size() : nl + 1;
    ++n;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::vector<std::string_view> words;
    for (std::size_t k = 0; k < line.size();) {
      while (k < line.size() && (line[k] == ' ' || line[k] == '\t')) ++k;
      const std::size_t b = k;
      while (k < line.size() && line[k] != ' ' && line[k] != '\t') ++k;
      if (k > b) words.push_back(line.substr(b, k - b));
    }
    if (words.empty()) continue;  // blank or comment line
    if (words.size() != 2)
      throw ConfigError(file, n, "", "",
                        fmt::format("{}: {} column(s), expected two (z value)", key, words.size()),
                        two_columns);
    double zv[2];
    for (int c = 0; c < 2; ++c)
      if (!finite_number(words[c], zv[c]))
        throw ConfigError(file, n, "", "",
                          fmt::format("{}: {} '{}' is not a finite number", key,
                                      c == 0 ? "z" : "value", quote_for_message(words[c], 60)),
                          two_columns);
    const double v = zv[1];
    if (!(v >= spec.lo && v <= spec.hi))
      throw ConfigError(file, n, "", "", fmt::format("{}: value {} out of range", key, v),
                        fmt::format("values in [{}, {}]", spec.lo, spec.hi));
    const double z = units.to_scaled(zv[0], Dim::length);
    const double scaled = units.to_scaled(v, spec.value_dim);
    // Finite in the file's SI units, and out of range in the case's scaled ones (a d_s of 1e-12 m
    // with D = 1e300 m^2/s): the solve then failed, exit 3, naming no key.
    if (!std::isfinite(z) || !std::isfinite(scaled))
      throw ConfigError(file, n, "", "",
                        fmt::format("{}: {} {:g} overflows in the case's scaled units (d_s, "
                                    "sqrt(d_s/g), small-particle mass)",
                                    key, std::isfinite(z) ? "value" : "z",
                                    std::isfinite(z) ? v : zv[0]),
                        "a value whose scaled size is finite");
    if (!prof.z.empty() && !(z > prof.z.back()))
      throw ConfigError(file, n, "", "",
                        fmt::format("{}: z {} is not above the previous point's", key, zv[0]),
                        "z strictly ascending, one point per line");
    prof.z.push_back(z);
    prof.value.push_back(scaled);
  }
  if (prof.z.size() < 2)
    throw ConfigError(file, 0, "", "", fmt::format("{}: a profile needs at least two points", key),
                      two_columns);
  return prof;
}

std::string case_relative_path(const Case& c, const std::string& rel) {
  fs::path p(rel);
  if (p.is_relative() && !c.path.empty()) p = fs::path(c.path).parent_path() / p;
  return p.string();
}

std::vector<std::string> case_input_files(const Case& c) {
  std::vector<std::string> files;
  if (!c.path.empty()) files.push_back(c.path);
  for (const std::string* rel : {&c.pde_q_file, &c.pde_D_file, &c.pde_initial_file})
    if (!rel->empty()) files.push_back(case_relative_path(c, *rel));
  return files;
}

continuum::Profile read_profile_file(const Case& c, const std::string& key, const std::string& rel,
                                     const SourceRef& src, ProfileSpec spec) {
  const fs::path p = case_relative_path(c, rel);
  const std::string quoted = "\"" + rel + "\"";
  std::error_code ec;
  const auto st = fs::status(p, ec);
  if (!fs::exists(st))
    throw ConfigError(src.file, src.line, key, quoted, "file not found",
                      fmt::format("an existing file (looked for {})", p.string()));
  if (fs::is_directory(st))
    throw ConfigError(src.file, src.line, key, quoted,
                      fmt::format("{} is a directory", p.string()), "a profile file (z value)");
  if (!fs::is_regular_file(st))
    throw ConfigError(src.file, src.line, key, quoted,
                      fmt::format("{} is not a regular file", p.string()),
                      "a profile file (z value)");
  std::ifstream in(p, std::ios::binary);
  if (!in)
    throw ConfigError(src.file, src.line, key, quoted, fmt::format("cannot read {}", p.string()),
                      "a readable profile file");
  std::string text(max_profile_file_bytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > max_profile_file_bytes)
    throw ConfigError(src.file, src.line, key, quoted,
                      fmt::format("{} is larger than {} MiB", p.string(), max_profile_file_bytes >> 20),
                      "a profile file of two columns (z value)");
  return parse_profile_text(text, p.string(), key, c.units, spec);
}

}  // namespace sift::coupling
