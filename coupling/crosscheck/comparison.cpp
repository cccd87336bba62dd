#include "sift/coupling/crosscheck/comparison.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace sift::coupling::crosscheck {

namespace {

// The seed mean, and the standard error of the mean from the seeds' spread (NaN below 2 seeds).
Measured seed_spread(const std::vector<Measured>& m) {
  const double n = static_cast<double>(m.size());
  double mean = 0.0;
  for (const auto& x : m) mean += x.value / n;
  if (m.size() < 2) return {mean, NAN, static_cast<int>(m.size())};
  double var = 0.0;
  for (const auto& x : m) var += (x.value - mean) * (x.value - mean);
  return {mean, std::sqrt(var / (n - 1) / n), static_cast<int>(m.size())};
}

// Seed mean and its error: the runs' block errors or the seed spread, whichever is larger.
Measured combine_values(const std::vector<Measured>& m) {
  Measured r = seed_spread(m);
  double se2 = 0.0;
  for (const auto& x : m) se2 += x.se * x.se;
  const double blocks = std::sqrt(se2) / static_cast<double>(m.size());  // NaN if a run has none
  if (!std::isfinite(r.se)) r.se = blocks;
  else if (std::isfinite(blocks)) r.se = std::max(r.se, blocks);
  return r;
}

// b's series at a's points, linear in x; NaN outside b's range.
double at(const Series& s, const std::vector<double>& v, double x) {
  if (s.x.empty() || x < s.x.front() || x > s.x.back()) return NAN;
  const auto it = std::lower_bound(s.x.begin(), s.x.end(), x);
  const std::size_t k = static_cast<std::size_t>(it - s.x.begin());
  if (k == 0 || s.x[k] == x) return v[k];  // on a node: its value (a NaN neighbour must not leak)
  const double w = (x - s.x[k - 1]) / (s.x[k] - s.x[k - 1]);
  return (1 - w) * v[k - 1] + w * v[k];
}

// Student's t, two-sided 99.73% (the normal law's 3 sigma), by degrees of freedom.
double t_quantile(int dof) {
  static const double table[][2] = {{1, 235.8}, {2, 19.21}, {3, 9.22}, {4, 6.62}, {5, 5.51},
                                    {6, 4.90}, {8, 4.28}, {10, 3.96}, {15, 3.59}, {20, 3.42},
                                    {30, 3.27}, {60, 3.13}, {120, 3.07}};
  double q = table[0][1];  // the row at or below dof: never less cautious than t itself
  for (const auto& row : table)
    if (row[0] <= dof) q = row[1];
  return q;
}

// Whether the point of s nearest to x is inside the flow.
bool inside_at(const Series& s, double x) {
  if (s.x.empty() || s.inside.size() != s.x.size()) return true;
  const auto it = std::lower_bound(s.x.begin(), s.x.end(), x);
  std::size_t k = static_cast<std::size_t>(it - s.x.begin());
  if (k == s.x.size() || (k > 0 && x - s.x[k - 1] < s.x[k] - x)) --k;
  return s.inside[k];
}

// Welch-Satterthwaite degrees of freedom of err_a^2 + err_b^2 (each from n - 1).
double welch_dof(double ea, int na, double eb, int nb) {
  const double a = ea * ea, b = eb * eb;
  return (a + b) * (a + b) / (a * a / (na - 1) + b * b / (nb - 1));
}

}  // namespace

double t_bound(double dof) { return t_quantile(static_cast<int>(std::floor(std::max(1.0, dof)))); }

double scalar_bound(int n_a, int n_b) {
  if (n_a < 2 || n_b < 2) return scalar_z_max;
  return t_quantile(n_a + n_b - 2);
}

double profile_bound(int n_a, int n_b) {
  if (n_a < 2 || n_b < 2) return profile_rms_z_max;
  const int dof = n_a + n_b - 2;
  if (dof <= 2) return profile_rms_z_max * t_quantile(dof) / scalar_z_max;
  return profile_rms_z_max * std::sqrt(dof / (dof - 2.0));
}

SideSummary combine(const std::vector<RunSummary>& runs) {
  SideSummary out;
  out.runs = static_cast<int>(runs.size());
  if (runs.empty()) return out;
  std::map<std::string, bool> names;  // every scalar any run has, and whether it is a fit residual
  for (const auto& r : runs)
    for (const auto& [name, m] : r.scalars)
      names[name] = names[name] || (r.spread_only.count(name) && r.spread_only.at(name));
  for (const auto& [name, fit] : names) {
    std::vector<Measured> m;
    for (const auto& r : runs)
      if (auto it = r.scalars.find(name); it != r.scalars.end() && std::isfinite(it->second.value))
        m.push_back(it->second);
    out.spread_only[name] = fit;
    if (m.empty()) {
      out.scalars[name] = {NAN, NAN, 0};  // no run has it (e.g. every one still accelerating)
      continue;
    }
    out.scalars[name] = fit ? seed_spread(m) : combine_values(m);
  }
  for (const auto& [name, first] : runs.front().series) {
    Series s = first;
    s.n = 0;
    for (std::size_t p = 0; p < s.x.size(); ++p) {
      std::vector<Measured> m;
      bool inside = true;
      for (const auto& r : runs) {
        const auto it = r.series.find(name);
        if (it == r.series.end()) continue;
        const Series& q = it->second;
        // A missing error stays missing: the seed spread (or nothing) must stand in for it.
        const double v = at(q, q.value, s.x[p]), e = at(q, q.se, s.x[p]);
        if (std::isfinite(v)) m.push_back({v, e});
        inside = inside && inside_at(q, s.x[p]);
      }
      const Measured c = m.empty() ? Measured{NAN, NAN, 0} : combine_values(m);
      s.n = std::max(s.n, c.n);
      s.value[p] = c.value;
      s.se[p] = c.se;
      s.inside[p] = inside;
    }
    out.series[name] = s;
  }
  return out;
}

Verdict compare(const SideSummary& a, const SideSummary& b) {
  Verdict v;
  std::map<std::string, bool> names;
  for (const auto* side : {&a, &b})
    for (const auto& [name, m] : side->scalars) names[name] = true;
  int judged = 0;
  for (const auto& [name, unused] : names) {
    const Measured none{NAN, NAN, 0};
    const Measured& ma = a.scalars.count(name) ? a.scalars.at(name) : none;
    const Measured& mb = b.scalars.count(name) ? b.scalars.at(name) : none;
    Row r{name};
    r.a = ma.value, r.a_se = ma.se, r.b = mb.value, r.b_se = mb.se;
    // Measured on one side only (no run of the other reached a steady fit): reported, not
    // judged; a few seeds of a flow near a threshold reach it by chance, and an arrested or
    // faster flow on one engine shows in the profiles, which are always compared.
    const double err = std::hypot(ma.se, mb.se);
    r.judged = std::isfinite(ma.value) && std::isfinite(mb.value) && std::isfinite(err) && err > 0.0;
    r.z = r.judged ? (ma.value - mb.value) / err : NAN;
    r.bound = ma.n >= 2 && mb.n >= 2 && std::isfinite(err) && err > 0.0
                  ? t_bound(welch_dof(ma.se, ma.n, mb.se, mb.n))
                  : scalar_z_max;
    r.agree = !r.judged || std::fabs(r.z) <= r.bound;
    judged += r.judged;
    v.agree = v.agree && r.agree;
    v.rows.push_back(r);
  }
  for (const auto& [name, sa] : a.series) {
    const auto it = b.series.find(name);
    if (it == b.series.end()) continue;
    const Series& sb = it->second;
    Row r{name};
    r.series = true;
    double z2 = 0.0;
    for (std::size_t p = 0; p < sa.x.size(); ++p) {
      if (!sa.inside[p]) continue;
      const double vb = at(sb, sb.value, sa.x[p]), eb = at(sb, sb.se, sa.x[p]);
      const double err = std::hypot(sa.se[p], eb);
      if (!std::isfinite(vb) || !std::isfinite(sa.value[p]) || !(err > 0.0)) continue;
      const double z = (sa.value[p] - vb) / err;
      z2 += z * z;
      ++r.points;
    }
    r.judged = r.points > 0;
    r.z = r.judged ? std::sqrt(z2 / r.points) : NAN;
    r.bound = profile_bound(sa.n, sb.n);
    r.agree = !r.judged || r.z <= r.bound;
    judged += r.judged;
    v.agree = v.agree && r.agree;
    v.rows.push_back(r);
  }
  if (judged == 0) v.agree = false;  // nothing compared is no agreement
  return v;
}

std::string markdown(const Verdict& v, const std::string& name_a, const std::string& name_b) {
  std::string s = fmt::format("| quantity | {} | {} | z | bound | agree |\n|---|---|---|---|---|---|\n",
                              name_a, name_b);
  for (const Row& r : v.rows) {
    const std::string verdict = !r.judged ? "not judged" : r.agree ? "yes" : "**no**";
    if (r.series)
      s += fmt::format("| {} ({} points) | | | rms {} | {:.2f} | {} |\n", r.name, r.points,
                       r.judged ? fmt::format("{:.2f}", r.z) : "–", r.bound, verdict);
    else
      s += fmt::format("| {} | {:.4g} ± {:.2g} | {:.4g} ± {:.2g} | {} | {:.2f} | {} |\n", r.name,
                       r.a, r.a_se, r.b, r.b_se, r.judged ? fmt::format("{:.2f}", r.z) : "–",
                       r.bound, verdict);
  }
  s += fmt::format("\nRule: per engine, the seed mean with error max(sqrt(Σ se²)/N, sd/√N); "
                   "z = Δ / sqrt(err_a² + err_b²); scalars agree at |z| ≤ {}, profiles and "
                   "histories at rms z ≤ {} over the points inside the flow, both bounds widened "
                   "to Student's t when the errors come from few seeds (N ≥ 2 on both sides). "
                   "Fit residuals (q_com, q_pde_fit) are judged from the seed spread only "
                   "(N ≥ 2); a quantity measured on one side only is reported, not judged. "
                   "With one seed a side the errors are one run's block errors, which "
                   "understate how far a realisation's means wander (on the paper's soft scene "
                   "the 10-s mean velocity of realisations on one base spreads 4 times "
                   "its block error; docs/engines.md): use --seeds 3 or more.\n\n"
                   "Verdict: **{}**\n",
                   scalar_z_max, profile_rms_z_max, v.agree ? "agree" : "disagree");
  return s;
}

}  // namespace sift::coupling::crosscheck
