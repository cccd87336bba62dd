#include "sift/progress.hpp"

#include <exception>

#include <fmt/core.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>

namespace sift {

// Whole seconds first, so that 779.6 s is 13m00s, not 12m60s.
std::string format_seconds(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long r = std::lround(s);
  if (r < 60) return fmt::format("{}s", r);
  if (r < 3600) return fmt::format("{}m{:02d}s", r / 60, r % 60);
  const long m = (r + 30) / 60;  // whole minutes
  return fmt::format("{}h{:02d}m", m / 60, m % 60);
}

Progress::Style Progress::detect_style(bool quiet) {
  if (quiet) return Style::quiet;
  const char* ci = std::getenv("CI");
  if (ci && *ci && std::string(ci) != "0" && std::string(ci) != "false") return Style::quiet;
  return isatty(fileno(stderr)) ? Style::terminal : Style::plain;
}

Progress::Progress(Style style, std::FILE* out, double plain_interval_s)
    : style_(style), out_(out), plain_interval_s_(plain_interval_s) {}

Progress::~Progress() {
  if (active_) stop(std::uncaught_exceptions() > 0 ? "failed" : "");
}

void Progress::begin(const std::string& phase, double t_begin, double t_end,
                     const std::string& unit, const std::string& time_unit) {
  if (active_) finish();
  phase_ = phase;
  unit_ = unit;
  time_unit_ = unit.empty() ? time_unit : "";
  t_begin_ = t_last_ = t_begin;
  t_end_ = t_end;
  start_ = last_print_ = clock::now();
  active_ = true;
}

void Progress::update(double t) {
  t_last_ = t;
  if (style_ == Style::quiet || !active_) return;
  const auto now = clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  const double interval = style_ == Style::terminal ? 0.25 : plain_interval_s_;
  if (since < interval) return;
  last_print_ = now;
  print(t, false);
}

void Progress::finish() {
  if (!active_) return;
  if (style_ != Style::quiet) print(t_end_, true);
  active_ = false;
}

void Progress::finish_at_last() {
  if (!active_) return;
  if (style_ != Style::quiet) print(t_last_, true);
  active_ = false;
}

void Progress::stop(const std::string& why) {
  if (!active_) return;
  if (style_ != Style::quiet) print(t_last_, true, why.empty() ? "stopped" : why);
  active_ = false;
}

void Progress::print(double t, bool final, const std::string& why) {
  const double elapsed = std::chrono::duration<double>(clock::now() - start_).count();
  const double done = t - t_begin_;
  const double total = t_end_ - t_begin_;
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = rate > 0 ? (total - done) / rate : NAN;
  const double percent = total > 0 ? 100.0 * done / total : 100.0;
  std::string line;
  // Simulated time reads "t = 12/600"; a count of things (a unit given) "3/15 runs".
  const char* what = unit_.empty() ? "t = " : "";
  const std::string& u = unit_.empty() ? time_unit_ : unit_;
  if (final && !why.empty()) {
    line = fmt::format("{}: {} at {}{:.4g}{} of {:.4g}{}, after {}", phase_, why, what, t, u,
                       t_end_, u, format_seconds(elapsed));
  } else if (final) {
    line = fmt::format("{}: done, {}{:.4g}{} in {}", phase_, what, t, u, format_seconds(elapsed));
  } else {
    line = fmt::format("{}: {}{:.4g}/{:.4g}{} ({:.1f}%), {:.3g}{}/s, ETA {}", phase_, what, t,
                       t_end_, u, percent, rate, u, format_seconds(eta));
  }
  if (style_ == Style::terminal) {
    fmt::print(out_, "\r\033[K{}{}", line, final ? "\n" : "");
  } else {
    fmt::print(out_, "{}\n", line);
  }
  std::fflush(out_);
}

}  // namespace sift
