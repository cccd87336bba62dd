#include "sift/error.hpp"

#include <fmt/core.h>

namespace sift {

std::string quote_for_message(std::string_view s, std::size_t max) {
  // Control characters written as escapes, so that the message stays one line.
  std::string out;
  std::size_t k = 0;
  for (; k < s.size() && out.size() < max; ++k) {
    const auto ch = static_cast<unsigned char>(s[k]);
    if (ch == '\n') out += "\\n";
    else if (ch == '\t') out += "\\t";
    else if (ch == '\r') out += "\\r";
    else if (ch < 0x20 || ch == 0x7f) out += fmt::format("\\x{:02x}", ch);
    else out += static_cast<char>(ch);
  }
  if (k == s.size()) return out;
  // Cut at a character boundary, not inside a UTF-8 sequence.
  while (k > 0 && (static_cast<unsigned char>(s[k]) & 0xc0) == 0x80) {
    --k;
    out.pop_back();
  }
  return out + fmt::format("\u2026({} bytes)", s.size());
}

namespace {
std::string config_message(const std::string& file, int line, const std::string& key,
                           const std::string& value, const std::string& problem,
                           const std::string& allowed) {
  // Every part quoted at most a few hundred characters: a 5 MB value gives a short line.
  std::string where = file.empty() ? std::string("<input>") : quote_for_message(file, 300);
  if (line > 0) where += fmt::format(":{}", line);
  std::string msg = fmt::format("{}: ", where);
  if (!key.empty()) msg += fmt::format("key '{}'", quote_for_message(key, 200));
  if (!value.empty()) msg += fmt::format(" = {}", quote_for_message(value, 200));
  if (!key.empty() || !value.empty()) msg += ": ";
  msg += quote_for_message(problem, 1000);
  if (!allowed.empty()) msg += fmt::format(" (allowed: {})", quote_for_message(allowed, 500));
  return msg;
}
}  // namespace

ConfigError::ConfigError(std::string file, int line, std::string key, std::string value,
                         std::string problem, std::string allowed)
    : std::runtime_error(config_message(file, line, key, value, problem, allowed)),
      file_(std::move(file)),
      key_(std::move(key)),
      value_(std::move(value)),
      problem_(std::move(problem)),
      allowed_(std::move(allowed)),
      line_(line) {}

IoError::IoError(std::string path, std::string object, std::string problem)
    : std::runtime_error(object.empty()
                             ? fmt::format("{}: {}", quote_for_message(path, 300),
                                           quote_for_message(problem, 1000))
                             : fmt::format("{}: {}: {}", quote_for_message(path, 300),
                                           quote_for_message(object, 300),
                                           quote_for_message(problem, 1000))),
      path_(std::move(path)),
      object_(std::move(object)) {}

SolverError::SolverError(std::string name, double t, int flag, std::string flag_name)
    : std::runtime_error(
          fmt::format("{} failed at t = {:.6g} with flag {} ({})", name, t, flag, flag_name)),
      name_(std::move(name)),
      t_(t),
      flag_(flag) {}

SimulationError::SimulationError(double t, long long step, long long particle,
                                 std::string what_happened, std::string time_unit)
    : std::runtime_error(
          particle >= 0
              ? fmt::format("simulation stopped at t = {:.6g}{} (step {}), particle {}: {}", t,
                            time_unit, step, particle, what_happened)
              : fmt::format("simulation stopped at t = {:.6g}{} (step {}): {}", t, time_unit, step,
                            what_happened)),
      t_(t),
      step_(step),
      particle_(particle),
      what_happened_(std::move(what_happened)) {}

}  // namespace sift
