#include "sift/coupling/pipeline/overlap_record.hpp"

#include <fmt/core.h>

namespace sift::coupling {

double OverlapRecord::over(double t0, double t1) const {
  double m = 0.0;
  if (peak.empty()) return m;
  // An interval [k I, (k+1) I) meets [t0, t1] unless it ends at or before t0.
  const double eps = 1e-9 * interval;
  for (std::size_t k = bin(t0 + eps); k <= bin(t1 - eps); ++k) m = std::max(m, peak[k]);
  return m;
}

void write_settle_attributes(const h5::Group& root, const Case& c, const dem::SettleResult& s) {
  const h5::Group g = root.require_group("dem");
  g.set_attr("settle_time", c.units.to_user(s.time, Dim::time));
  g.set_attr("settle_steps", static_cast<std::int64_t>(s.steps));
  g.set_attr("settle_speed", c.units.to_user(c.dem.settle_speed, Dim::velocity));
  g.set_attr("settle_final_rms_speed", c.units.to_user(s.final_rms_speed, Dim::velocity));
  g.set_attr("settle_max_overlap", s.peak_overlap);
  g.set_attr("settle_converged", s.converged ? 1 : 0);
}

void write_overlap_record(const h5::Group& root, const Case& c, const OverlapRecord& r,
                          const std::vector<cg::CgWindowResult>& windows) {
  const h5::Group g = root.require_group("dem");
  std::vector<double> t0(r.peak.size());
  for (std::size_t k = 0; k < t0.size(); ++k)
    t0[k] = c.units.to_user(static_cast<double>(k) * r.interval, Dim::time);
  g.write("max_overlap_t0", t0);
  g.write("max_overlap", r.peak);
  std::vector<double> per_window;
  for (const auto& w : windows) {
    if (w.window.steady) g.set_attr("steady_max_overlap", r.over(w.window.t0, w.window.t1));
    else per_window.push_back(r.over(w.window.t0, w.window.t1));
  }
  g.write("window_max_overlap", per_window);
  g.set_attr("max_overlap", r.peak.empty() ? 0.0 : *std::max_element(r.peak.begin(), r.peak.end()));
}

std::string overlap_summary(const Case& c, const OverlapRecord& r,
                            const std::vector<cg::CgWindowResult>& windows) {
  const double all = r.peak.empty() ? 0.0 : *std::max_element(r.peak.begin(), r.peak.end());
  std::string steady = "";
  for (const auto& w : windows)
    if (w.window.steady)
      steady = fmt::format(", {:.3g}% in the steady window", 100 * r.over(w.window.t0, w.window.t1));
  std::string s = fmt::format(
      "\nLargest overlap: {:.3g}% of the smaller diameter over the run{} (per window: "
      "/dem/window_max_overlap).\n",
      100 * all, steady);
  if (r.settle) {
    const std::string u = c.units.si ? " s" : "";
    s += fmt::format("Settled before t = 0 for {:.4g}{} ({} steps, speeds capped at {:.3g}{}, "
                     "largest overlap {:.3g}%){}.\n",
                     c.units.to_user(r.settle->time, Dim::time), u, r.settle->steps,
                     c.units.to_user(c.dem.settle_speed, Dim::velocity), c.units.si ? " m/s" : "",
                     100 * r.settle->peak_overlap,
                     r.settle->converged ? "" : "; NOT at rest when dem.settle_max_time ran out");
  }
  return s;
}

}  // namespace sift::coupling
