#pragma once
// Errors with context. Libraries throw these; only apps/ prints them and picks the exit code
// (DESIGN §7: 2 for bad input, 1 for a failed verdict, non-zero for a failed run).
#include <stdexcept>
#include <string>
#include <string_view>

namespace sift {

// `s` for an error message: control characters escaped (\n, \x01), and when longer than `max`
// bytes cut there (at a UTF-8 character boundary) with "…(N bytes)" after it. Every part of a
// ConfigError's and an IoError's message goes through it.
std::string quote_for_message(std::string_view s, std::size_t max = 200);

// Bad input: a case file, a --set override, a command-line value or an input file.
// what() is the whole one-line message: "FILE:LINE: key 'K' = V: PROBLEM (allowed: ...)".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, std::string key, std::string value, std::string problem,
              std::string allowed);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& value() const { return value_; }
  const std::string& allowed() const { return allowed_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_, key_, value_, problem_, allowed_;
  int line_;
};

// A file that cannot be read or written, or an object missing from it.
class IoError : public std::runtime_error {
 public:
  IoError(std::string path, std::string object, std::string problem);
  const std::string& path() const { return path_; }
  const std::string& object() const { return object_; }

 private:
  std::string path_, object_;
};

// A numerical solver (SUNDIALS, GSL) that failed: which routine, at which time, with which flag.
class SolverError : public std::runtime_error {
 public:
  SolverError(std::string name, double t, int flag, std::string flag_name);
  const std::string& name() const { return name_; }
  double t() const { return t_; }
  int flag() const { return flag_; }

 private:
  std::string name_;
  double t_;
  int flag_;
};

// A simulation that went wrong (non-finite state, excessive overlap, lost particle): time, step,
// particle and what happened.
// The engines throw it in their own (scaled) time; the job that knows the case's units rethrows
// it with in_units(), so the message reads in seconds for an SI case.
class SimulationError : public std::runtime_error {
 public:
  SimulationError(double t, long long step, long long particle, std::string what_happened,
                  std::string time_unit = "");
  double t() const { return t_; }
  long long step() const { return step_; }
  long long particle() const { return particle_; }
  const std::string& what_happened() const { return what_happened_; }
  // The same error with t multiplied by time_scale and printed with unit (e.g. " s"), and
  // `prefix` before what happened (e.g. "while settling before t = 0: ").
  SimulationError in_units(double time_scale, const std::string& unit,
                           const std::string& prefix = "") const {
    return SimulationError(t_ * time_scale, step_, particle_, prefix + what_happened_, unit);
  }

 private:
  double t_;
  long long step_, particle_;
  std::string what_happened_;
};

// A run stopped by SIGINT/SIGTERM after writing its checkpoint: not a failure of the run, so a
// sweep stops handing out work instead of recording it as failed.
class Interrupted : public SimulationError {
 public:
  using SimulationError::SimulationError;
};

}  // namespace sift
