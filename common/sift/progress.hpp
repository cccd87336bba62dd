#pragma once
// Progress of a long command: one updating status line on a terminal (phase, simulated time,
// rate, ETA), a plain line every few seconds when stderr is not a terminal (logs, CI), nothing
// with quiet. Updates are cheap to call often: they return at once unless it is time to print.
#include <chrono>
#include <cstdio>
#include <string>

namespace sift {

// A duration for people: "45s", "13m00s", "2h05m"; "?" when unknown.
std::string format_seconds(double seconds);

class Progress {
 public:
  enum class Style { terminal, plain, quiet };
  static Style detect_style(bool quiet);

  explicit Progress(Style style, std::FILE* out = stderr, double plain_interval_s = 5.0);
  ~Progress();

  // Starts a phase that runs simulated time from t_begin to t_end ("t = 12/600", time_unit
  // appended, e.g. " s" in SI cases), or a count of things when unit is given ("3/15 runs").
  void begin(const std::string& phase, double t_begin, double t_end, const std::string& unit = "",
             const std::string& time_unit = "");
  void update(double t);
  // Ends the phase that reached t_end; on a terminal the status line is replaced by a summary.
  void finish();
  // Ends a phase whose t_end was a bound, done at the last update (a fit's solves).
  void finish_at_last();
  // Ends a phase that did not reach t_end (a failure, a signal): "PHASE: stopped at t = T (why)".
  // A Progress destroyed while a phase is active (an exception unwinding) does the same, so a
  // failed run never reads "done".
  void stop(const std::string& why);

 private:
  void print(double t, bool final, const std::string& why = "");
  using clock = std::chrono::steady_clock;
  Style style_;
  std::FILE* out_;
  double plain_interval_s_;
  std::string phase_, unit_, time_unit_;
  double t_begin_ = 0, t_end_ = 1, t_last_ = 0;
  clock::time_point start_, last_print_;
  bool active_ = false;
};

}  // namespace sift
