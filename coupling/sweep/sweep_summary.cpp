#include "sift/coupling/sweep/sweep_summary.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/io/run_file.hpp"
#include "sift/coupling/sweep/run_point.hpp"
#include "sift/error.hpp"
#include "sift/h5/h5.hpp"
#include "sift/version.hpp"

namespace sift::coupling::sweep {

namespace {

namespace fs = std::filesystem;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Where each result lives in a run file (DESIGN §8): group and attribute.
struct Source {
  const char* column;
  const char* group;
  const char* attr;
};
constexpr Source sources[] = {
    {"B", "fit/steady", "B"},           {"B_se", "fit/steady", "B_se"},
    {"B_kin", "fit/steady", "B_kin"},   {"B_kin_se", "fit/steady", "B_kin_se"},
    {"c", "fit/steady", "c"},           {"c_se", "fit/steady", "c_se"},
    {"q", "fit/steady", "q"},           {"q_se", "fit/steady", "q_se"},
    {"w_rel", "fit/steady", "w_rel"},   {"h", "fit/steady", "h"},
    {"q_eq9", "fit", "q_eq9"},          {"q_eq9_se", "fit", "q_eq9_se"},
    {"q_wrel", "fit", "q_wrel"},        {"q_wrel_se", "fit", "q_wrel_se"},
    {"q_com", "fit", "q_com"},          {"q_com_se", "fit", "q_com_se"},
    {"q_pde_fit", "fit", "q_pde_fit"},  {"q_pde_fit_se", "fit", "q_pde_fit_se"},
    {"D_pde_fit", "fit", "D_pde_fit"},  {"D_pde_fit_se", "fit", "D_pde_fit_se"},
    {"t_e", "fit", "t_e"},              {"mean_l1", "compare", "mean_l1"},
    {"max_com_error", "compare", "max_com_error"},
    {"rise_dem", "compare", "rise_dem"}, {"rise_pde", "compare", "rise_pde"},
};

std::string attr_string_or(const h5::Group& root, const std::string& group, const std::string& attr,
                           const std::string& fallback) {
  if (!root.exists(group)) return fallback;
  const h5::Group g = root.open_group(group);
  return g.has_attr(attr) ? g.attr_string(attr) : fallback;
}

void read_results(RunRecord& r, const std::string& path) {
  h5::File f(path, h5::File::Mode::read_only);
  const h5::Group root = f.root();
  for (const auto& s : sources) {
    double v = nan;
    if (root.exists(s.group)) {
      const h5::Group g = root.open_group(s.group);
      if (g.has_attr(s.attr)) v = g.attr_double(s.attr);
    }
    r.values[s.column] = v;
  }
  const double D = r.values["D_pde_fit"];
  r.values["Pe"] = D > 0 ? r.values["q_pde_fit"] * r.values["h"] / D : nan;
  r.values["wall_s"] = r.outcome.wall_s;
  r.verdict = attr_string_or(root, "compare", "verdict", "");
  r.flow_state = attr_string_or(root, "fit", "flow_state", "");
  r.units = root.has_attr("units") ? root.attr_string("units") : "scaled";
}

bool same_group(const Plan& plan, const Point& a, const std::vector<std::size_t>& at) {
  const int seed = seed_axis(plan);
  for (std::size_t i = 0; i < plan.axes.size(); ++i)
    if (static_cast<int>(i) != seed && a.at[i] != at[i]) return false;
  return true;
}

std::string plus_minus(const GroupStats& g, const std::string& col) {
  const double m = g.mean.at(col), s = g.std.at(col);
  if (!std::isfinite(m)) return "–";
  if (g.n_ok < 2 || !std::isfinite(s)) return fmt::format("{:.4g}", m);
  return fmt::format("{:.4g} ± {:.2g}", m, s);
}

}  // namespace

const std::vector<std::string>& result_columns() {
  static const std::vector<std::string> cols = [] {
    std::vector<std::string> c;
    for (const auto& s : sources) c.emplace_back(s.column);
    c.emplace_back("Pe");
    c.emplace_back("wall_s");
    return c;
  }();
  return cols;
}

Summary summarise(const Plan& plan, const std::string& out_dir, const std::vector<RunOutcome>& outcomes) {
  Summary s;
  s.runs.resize(plan.points.size());
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    s.runs[k].point = &plan.points[k];
    s.runs[k].outcome.index = k;
    s.runs[k].outcome.message = "not run";
    for (const auto& col : result_columns()) s.runs[k].values[col] = nan;
  }
  for (const auto& o : outcomes)
    if (o.index < s.runs.size()) s.runs[o.index].outcome = o;
  for (auto& r : s.runs) {
    const RunStatus st = r.outcome.status;
    if (st == RunStatus::done || st == RunStatus::skipped) {
      try {
        read_results(r, run_file_of(out_dir, *r.point));
        r.ok = true;
      } catch (const std::exception& e) {
        r.outcome.status = RunStatus::failed;
        r.outcome.message = fmt::format("run file unreadable: {}", e.what());
      }
    }
    if (r.ok) {
      (st == RunStatus::done ? s.done : s.skipped)++;
      if (r.verdict != "pass") ++s.verdict_fail;
    } else {
      ++s.failed;
    }
  }
  // Groups: every combination of the non-seed axes, in plan order (first point of each).
  for (const auto& p : plan.points) {
    bool seen = false;
    for (const auto& g : s.groups) seen = seen || same_group(plan, p, g.at);
    if (seen) continue;
    GroupStats g;
    g.at = p.at;
    if (const int seed = seed_axis(plan); seed >= 0) g.at[seed] = 0;
    for (const auto& col : result_columns()) {
      double sum = 0, sum2 = 0;
      int n = 0;
      for (const auto& r : s.runs) {
        if (!same_group(plan, *r.point, g.at) || !r.ok) continue;
        const double v = r.values.at(col);
        if (!std::isfinite(v)) continue;
        sum += v;
        sum2 += v * v;
        ++n;
      }
      g.mean[col] = n > 0 ? sum / n : nan;
      g.std[col] = n > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1))) : nan;
    }
    for (const auto& r : s.runs) {
      if (!same_group(plan, *r.point, g.at)) continue;
      ++g.n;
      if (r.ok) ++g.n_ok;
      if (r.ok && r.verdict == "pass") ++g.n_pass;
    }
    s.groups.push_back(std::move(g));
  }
  return s;
}

void write_summary_h5(const std::string& path, const Plan& plan, const Summary& s) {
  const std::string partial = path + ".partial";
  try {
    h5::File f(partial, h5::File::Mode::create_truncate);
    const h5::Group root = f.root();
    root.set_attr("sift_version", sift::version);
    root.set_attr("git_commit", sift::git_commit);
    root.set_attr("created", utc_timestamp());
    root.set_attr("sweep_file", plan.sweep_file);
    root.set_attr("sweep_toml", read_text_file(plan.sweep_file, "sweep file"));
    root.set_attr("base", plan.base);
    root.set_attr("runs", static_cast<std::int64_t>(s.runs.size()));
    root.set_attr("done", s.done);
    root.set_attr("skipped", s.skipped);
    root.set_attr("failed", s.failed);
    root.set_attr("verdict_fail", s.verdict_fail);
    const int abscissa = abscissa_axis(plan), seed = seed_axis(plan);
    root.set_attr("abscissa", abscissa >= 0 ? plan.axes[abscissa].key : std::string());
    root.set_attr("seed_axis", seed >= 0 ? plan.axes[seed].key : std::string());
    std::string axes;
    for (const auto& a : plan.axes) axes += (axes.empty() ? "" : ",") + a.key;
    root.set_attr("axes", axes);
    root.set_attr("units", s.runs.empty() || s.runs.front().units.empty() ? "scaled" : s.runs.front().units);

    // /runs/NAME: everything about one run, strings included.
    for (const auto& r : s.runs) {
      const h5::Group g = root.require_group("runs/" + r.point->name);
      g.set_attr("index", static_cast<std::int64_t>(r.point->index));
      g.set_attr("status", status_name(r.outcome.status));
      g.set_attr("message", r.outcome.message);
      g.set_attr("verdict", r.verdict);
      g.set_attr("flow_state", r.flow_state);
      g.set_attr("resumed", r.outcome.resumed ? 1 : 0);
      g.set_attr("rank", r.outcome.rank);
      g.set_attr("overrides", fmt::format("{}", fmt::join(r.point->overrides, " ")));
      for (std::size_t i = 0; i < plan.axes.size(); ++i)
        g.set_attr(plan.axes[i].key, plan.axes[i].values[r.point->at[i]]);
      for (const auto& [col, v] : r.values) g.set_attr(col, v);
    }
    // /table: one column per quantity, one row per run, for plotting.
    const std::size_t n = s.runs.size();
    std::vector<std::int64_t> index(n), ok(n), pass(n), rank(n);
    for (std::size_t k = 0; k < n; ++k) {
      index[k] = static_cast<std::int64_t>(k);
      ok[k] = s.runs[k].ok;
      pass[k] = s.runs[k].ok && s.runs[k].verdict == "pass";
      rank[k] = s.runs[k].outcome.rank;
    }
    const h5::Dims dn{n};
    root.write("table/index", std::span<const std::int64_t>(index), dn);
    root.write("table/ok", std::span<const std::int64_t>(ok), dn);
    root.write("table/pass", std::span<const std::int64_t>(pass), dn);
    root.write("table/rank", std::span<const std::int64_t>(rank), dn);
    for (std::size_t i = 0; i < plan.axes.size(); ++i) {
      std::vector<double> v(n);
      for (std::size_t k = 0; k < n; ++k) v[k] = plan.axes[i].numbers[s.runs[k].point->at[i]];
      root.write("table/" + plan.axes[i].key, v);
    }
    for (const auto& col : result_columns()) {
      std::vector<double> v(n);
      for (std::size_t k = 0; k < n; ++k) v[k] = s.runs[k].values.at(col);
      root.write("table/" + col, v);
    }
    // /groups: mean and standard deviation over seeds per combination of the other axes.
    const std::size_t ng = s.groups.size();
    std::vector<std::int64_t> gn(ng), gok(ng), gpass(ng);
    for (std::size_t j = 0; j < ng; ++j) {
      gn[j] = s.groups[j].n;
      gok[j] = s.groups[j].n_ok;
      gpass[j] = s.groups[j].n_pass;
    }
    const h5::Dims dg{ng};
    root.write("groups/n", std::span<const std::int64_t>(gn), dg);
    root.write("groups/n_ok", std::span<const std::int64_t>(gok), dg);
    root.write("groups/n_pass", std::span<const std::int64_t>(gpass), dg);
    for (std::size_t i = 0; i < plan.axes.size(); ++i) {
      if (static_cast<int>(i) == seed) continue;
      std::vector<double> v(ng);
      for (std::size_t j = 0; j < ng; ++j) v[j] = plan.axes[i].numbers[s.groups[j].at[i]];
      root.write("groups/" + plan.axes[i].key, v);
    }
    for (const auto& col : result_columns()) {
      std::vector<double> m(ng), sd(ng);
      for (std::size_t j = 0; j < ng; ++j) {
        m[j] = s.groups[j].mean.at(col);
        sd[j] = s.groups[j].std.at(col);
      }
      root.write("groups/" + col + "_mean", m);
      root.write("groups/" + col + "_std", sd);
    }
    // Closed here, checked: the destructor's close cannot report a full disk, and a summary
    // whose last writes were lost was renamed into place (hostile-input hunt).
    f.flush();
    f.close();
  } catch (...) {
    std::error_code ec;
    fs::remove(partial, ec);
    throw;
  }
  std::error_code ec;
  fs::rename(partial, path, ec);
  if (ec) throw IoError(path, "", fmt::format("cannot rename {} into place: {}", partial, ec.message()));
}

std::string summary_table(const Plan& plan, const Summary& s) {
  const int seed = seed_axis(plan);
  std::string out = fmt::format("# sweep {}: {} runs ({} done now, {} already complete, {} failed; "
                                "{} with a failed verdict)\n\n",
                                plan.sweep_file, s.runs.size(), s.done, s.skipped, s.failed,
                                s.verdict_fail);
  if (seed >= 0)
    out += fmt::format("Mean ± standard deviation over {} = {} values.\n\n", plan.axes[seed].key,
                       plan.axes[seed].values.size());
  std::string head = "|", rule = "|";
  for (std::size_t i = 0; i < plan.axes.size(); ++i) {
    if (static_cast<int>(i) == seed) continue;
    head += fmt::format(" {} |", plan.axes[i].key);
    rule += "---|";
  }
  const char* shown[] = {"B", "B_kin", "c", "q_eq9", "q_wrel", "q_com", "q_pde_fit", "Pe", "mean_l1"};
  head += " ok | pass |";
  rule += "---|---|";
  for (const char* col : shown) {
    head += fmt::format(" {} |", col);
    rule += "---|";
  }
  out += head + "\n" + rule + "\n";
  for (const auto& g : s.groups) {
    std::string row = "|";
    for (std::size_t i = 0; i < plan.axes.size(); ++i)
      if (static_cast<int>(i) != seed) row += fmt::format(" {} |", plan.axes[i].values[g.at[i]]);
    row += fmt::format(" {}/{} | {} |", g.n_ok, g.n, g.n_pass);
    for (const char* col : shown) row += fmt::format(" {} |", plus_minus(g, col));
    out += row + "\n";
  }
  bool any_failed = false;
  for (const auto& r : s.runs) {
    if (r.ok) continue;
    if (!any_failed) out += "\nFailed runs:\n";
    any_failed = true;
    out += fmt::format("- {}: {}\n", r.point->name, r.outcome.message);
  }
  return out;
}

}  // namespace sift::coupling::sweep
