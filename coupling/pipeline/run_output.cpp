#include "sift/coupling/pipeline/run_output.hpp"

#include <fmt/core.h>

#include <cmath>
#include <filesystem>

#include "sift/coupling/io/plot_script.hpp"
#include "sift/coupling/io/run_file.hpp"
#include "sift/coupling/io/text_file.hpp"
#include "sift/error.hpp"

namespace sift::coupling {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Units of the fit results, for SI conversion.
Dim fit_dim(const std::string& name) {
  if (name == "q" || name == "q_ls" || name == "w_rel" || name == "u_mean") return Dim::velocity;
  if (name == "com_l" || name == "com_s" || name == "h" || name == "z_b" || name == "z_s") return Dim::length;
  return Dim::none;
}

// c has units of 1/time.
double fit_scale(const std::string& name, const Units& u) {
  if (name == "c" || name == "c_s") return 1.0 / u.time();
  return u.scale(fit_dim(name));
}

std::string fmt_pm(double v, double se, const std::string& unit = "") {
  if (!std::isfinite(v)) return "n/a";
  if (!std::isfinite(se)) return fmt::format("{:.4g}{}", v, unit);
  return fmt::format("{:.4g} ± {:.2g}{}", v, se, unit);
}

}  // namespace

void write_dem_attributes(const h5::Group& root, const Case& c, const DemRecord& dem) {
  const h5::Group g = root.require_group("dem");
  const auto& d = c.dem;
  const Units& u = c.units;
  g.set_attr("n_small", d.n_small);
  g.set_attr("n_large", d.n_large);
  g.set_attr("n_base", dem.n_base);
  g.set_attr("dt", u.to_user(dem.dt, Dim::time));
  g.set_attr("contact_time", u.to_user(d.contact_time, Dim::time));
  g.set_attr("restitution", d.restitution);
  g.set_attr("friction", d.friction);
  g.set_attr("angle", d.angle_deg);
  g.set_attr("Lx", u.to_user(d.length, Dim::length));
  g.set_attr("Ly", u.to_user(d.width, Dim::length));
  g.set_attr("seed", static_cast<std::int64_t>(d.seed));
  g.set_attr("size_ratio", d.size_ratio);
  g.set_attr("density", u.si ? u.density : 6.0 / M_PI);
  const Eigen::Vector3d grav = dem.gravity * (u.length() / (u.time() * u.time()));
  const std::vector<double> gv = {grav.x(), grav.y(), grav.z()};
  g.set_attr("gravity", std::span<const double>(gv));
  g.set_attr("engine", dem.engine);
  g.set_attr("engine_version", dem.engine_version);
  // OpenMP threads of sift's engine, MPI ranks of LAMMPS
  g.set_attr(dem.engine == "lammps" ? "ranks" : "threads", dem.workers);
}

void write_fit_group(const h5::Group& root, const Case& c, const Analysis& a) {
  const h5::Group g = root.require_group("fit");
  const Units& u = c.units;
  std::vector<double> t;
  for (const auto& w : a.transient) t.push_back(u.to_user(0.5 * (w.t0 + w.t1), Dim::time));
  g.write("t", t);
  auto column = [&](const std::string& name, auto get) {
    std::vector<double> v, se;
    for (const auto& w : a.transient) {
      v.push_back(get(w.value) * fit_scale(name, u));
      se.push_back(get(w.se) * fit_scale(name, u));
    }
    g.write(name, v);
    g.write(name + "_se", se);
  };
  fit::for_each_scalar([&](const char* name, auto member) {
    column(name, [member](const fit::SegregationFit& f) { return f.*member; });
  });
  column("h", [](const fit::SegregationFit& f) { return f.depth.h(); });
  column("z_b", [](const fit::SegregationFit& f) { return f.depth.z_b; });
  column("z_s", [](const fit::SegregationFit& f) { return f.depth.z_s; });
  g.set_attr("flow_state", flow_state_name(a.state));
  g.set_attr("flow_state_reason", a.state_reason);
  g.set_attr("t_e", u.to_user(a.t_e, Dim::time));
  const double vs = u.scale(Dim::velocity);
  g.set_attr("q_eq9", a.q.q_eq9 * vs);
  g.set_attr("q_eq9_se", a.q.q_eq9_se * vs);
  g.set_attr("B_pooled", a.q.B_pooled);
  g.set_attr("c_pooled", a.q.c_pooled / u.time());
  g.set_attr("q_wrel", a.q.q_wrel * vs);
  g.set_attr("q_wrel_se", a.q.q_wrel_se * vs);
  g.set_attr("q_com", a.q.q_com * vs);
  g.set_attr("q_com_se", a.q.q_com_se * vs);
  g.set_attr("q_pde_fit", a.q.q_pde * vs);
  g.set_attr("q_pde_fit_se", a.q.q_pde_se * vs);
  g.set_attr("D_pde_fit", a.q.D_pde * u.scale(Dim::diffusivity));
  g.set_attr("D_pde_fit_se", a.q.D_pde_se * u.scale(Dim::diffusivity));
  g.set_attr("pde_fit_converged", static_cast<std::int64_t>(a.q.pde_fit_converged));
  g.set_attr("pde_fit_at_bound", static_cast<std::int64_t>(a.q.pde_fit_at_bound));
  if (a.steady) {
    const h5::Group s = g.require_group("steady");
    s.set_attr("t0", u.to_user(a.steady->t0, Dim::time));
    s.set_attr("t1", u.to_user(a.steady->t1, Dim::time));
    fit::for_each_scalar([&](const char* name, auto member) {
      s.set_attr(name, a.steady->value.*member * fit_scale(name, u));
      s.set_attr(std::string(name) + "_se", a.steady->se.*member * fit_scale(name, u));
    });
    s.set_attr("h", u.to_user(a.steady->value.depth.h(), Dim::length));
    s.set_attr("z_b", u.to_user(a.steady->value.depth.z_b, Dim::length));
    s.set_attr("z_s", u.to_user(a.steady->value.depth.z_s, Dim::length));
  }
}

void write_compare_group(const h5::Group& root, const Case& c, const Analysis& a) {
  const h5::Group g = root.require_group("compare");
  const Units& u = c.units;
  g.set_attr("l1_max", c.verify.l1_max);
  g.set_attr("com_max", c.verify.com_max);
  g.set_attr("rise_max", c.verify.rise_max);
  g.set_attr("tolerances", fmt::format("l1_max = {}, com_max = {}, rise_max = {}, require_rise = {}",
                                       c.verify.l1_max, c.verify.com_max, c.verify.rise_max,
                                       c.verify.require_rise));
  if (a.one_species && a.state == FlowState::steady) {
    g.set_attr("verdict", "not applicable");
    g.set_attr("reason", "one species: segregation needs small and large particles");
    return;
  }
  if (!a.comparison) {
    g.set_attr("verdict", "fail");
    g.set_attr("reason", fmt::format("flow {}: {}", flow_state_name(a.state), a.state_reason));
    return;
  }
  const Comparison& m = *a.comparison;
  const auto nt = static_cast<std::uint64_t>(m.t.size());
  const auto nz = static_cast<std::uint64_t>(m.z.size());
  auto scaled = [&](std::vector<double> v, Dim d) {
    for (double& x : v) x = u.to_user(x, d);
    return v;
  };
  g.write("t", scaled(m.t, Dim::time));
  g.write("z", scaled(m.z, Dim::length));
  if (nz > 0) {
    g.write("phi_dem", m.phi_dem, {nt, nz});
    g.write("phi_pde", m.phi_pde, {nt, nz});
    g.write("l1", m.l1);
    g.write("com_dem", scaled(m.com_dem, Dim::length));
    g.write("com_pde", scaled(m.com_pde, Dim::length));
  }
  g.set_attr("verdict", m.pass ? "pass" : "fail");
  g.set_attr("reason", m.verdict_reason);
  g.set_attr("q", u.to_user(m.q, Dim::velocity));
  g.set_attr("q_route", m.q_source);
  g.set_attr("D", u.to_user(m.D, Dim::diffusivity));
  g.set_attr("h", u.to_user(m.h, Dim::length));
  g.set_attr("h_pde", u.to_user(m.pde_params.h, Dim::length));  // pde.depth where the case fixes it
  g.set_attr("mean_l1", m.mean_l1);
  g.set_attr("rise_dem", u.to_user(m.rise_dem, Dim::length));
  g.set_attr("rise_pde", u.to_user(m.rise_pde, Dim::length));
  g.set_attr("max_com_error", m.max_com_error);
  g.set_attr("t90_dem", u.to_user(m.t90_dem, Dim::time));
  g.set_attr("t90_pde", u.to_user(m.t90_pde, Dim::time));
}

std::string report_dir_for(const std::string& run_file) {
  return beside_run_file(run_file, "_report");
}

std::string summary_markdown(const Case& c, const Analysis& a, const DemRecord& dem,
                             const std::string& run_file) {
  const Units& u = c.units;
  const std::string tu = u.si ? " s" : "", vu = u.si ? " m/s" : "", lu = u.si ? " m" : "";
  const double vs = u.scale(Dim::velocity);
  std::string s = fmt::format("# sift run: {}\n\n", c.path);
  s += fmt::format("Run file `{}`; {} flowing + {} base particles, size ratio {}, "
                   "t_c = {:.4g}{}, {} steps of {} ({}).\n\n",
                   run_file, dem.n_flow, dem.n_base, c.dem.size_ratio,
                   u.to_user(c.dem.contact_time, Dim::time), tu, dem.steps, dem.engine,
                   dem.engine_version);
  s += fmt::format("Flow: **{}** ({}).", flow_state_name(a.state), a.state_reason);
  if (a.equilibrated >= 0) s += fmt::format(" Equilibrated at t_e = {:.4g}{}.", u.to_user(a.t_e, Dim::time), tu);
  s += "\n\n| quantity | value |\n|---|---|\n";
  if (a.steady) {
    const auto& v = a.steady->value;
    const auto& e = a.steady->se;
    s += fmt::format("| steady window | [{:.4g}, {:.4g}]{} |\n", u.to_user(a.steady->t0, Dim::time),
                     u.to_user(a.steady->t1, Dim::time), tu);
    s += fmt::format("| B (eq. 15), steady | {} |\n", fmt_pm(v.B, e.B));
    s += fmt::format("| B_ls, steady | {} |\n", fmt_pm(v.B_ls, e.B_ls));
    s += fmt::format("| B_kin, steady | {} |\n", fmt_pm(v.B_kin, e.B_kin));
    s += fmt::format("| flow depth h, steady | {:.4g}{} |\n", u.to_user(v.depth.h(), Dim::length), lu);
  }
  s += fmt::format("| B, c pooled from t_e to 90% segregation | {:.4g}, {:.4g}{} |\n", a.q.B_pooled,
                   a.q.c_pooled / u.time(), u.si ? " 1/s" : "");
  s += fmt::format("| q, eq. 9 (B g cos θ / c, pooled) | {} |\n", fmt_pm(a.q.q_eq9 * vs, a.q.q_eq9_se * vs, vu));
  s += fmt::format("| q, from w_l - w = q <φ_s>_l (pooled) | {} |\n", fmt_pm(a.q.q_wrel * vs, a.q.q_wrel_se * vs, vu));
  s += fmt::format("| q, centre-of-mass slope | {} |\n", fmt_pm(a.q.q_com * vs, a.q.q_com_se * vs, vu));
  const char* fit_state = a.q.pde_fit_at_bound    ? " (at a bound)"
                          : a.q.pde_fit_converged ? ""
                                                  : " (not converged)";
  s += fmt::format("| q, PDE least squares{} | {} |\n", fit_state,
                   fmt_pm(a.q.q_pde * vs, a.q.q_pde_se * vs, vu));
  s += fmt::format("| D, PDE least squares | {} |\n",
                   fmt_pm(a.q.D_pde * u.scale(Dim::diffusivity), a.q.D_pde_se * u.scale(Dim::diffusivity),
                          u.si ? " m²/s" : ""));
  if (a.comparison) {
    const auto& m = *a.comparison;
    s += fmt::format("| PDE seeded with q ({}), D, h | {:.4g}{}, {:.4g}, {:.4g}{} |\n", m.q_source, m.q * vs, vu,
                     m.D * u.scale(Dim::diffusivity), u.to_user(m.pde_params.h, Dim::length), lu);
    s += fmt::format("| mean L1(phi_l DEM, PDE) | {:.4f} (limit {}) |\n", m.mean_l1, c.verify.l1_max);
    s += fmt::format("| max centre-of-mass error | {:.4f} h (limit {}) |\n", m.max_com_error, c.verify.com_max);
    s += fmt::format("| mean w_l - w after t_e | {:.4g}{} |\n", m.mean_w_rel * vs, vu);
    s += fmt::format("| centre-of-mass rise after t_e, DEM / PDE | {:.4g} / {:.4g}{} |\n",
                     u.to_user(m.rise_dem, Dim::length), u.to_user(m.rise_pde, Dim::length), lu);
    // NaN: 90% was not reached before the last sample.
    auto t90 = [&](double t) {
      return std::isfinite(t) ? fmt::format("{:.4g}{}", u.to_user(t, Dim::time), tu)
                              : std::string("not reached");
    };
    s += fmt::format("| time to 90% segregation, DEM / PDE | {} / {} |\n", t90(m.t90_dem),
                     t90(m.t90_pde));
    s += fmt::format("\nVerdict: **{}** — {}\n", m.pass ? "pass" : "fail", m.verdict_reason);
  } else if (a.one_species && a.state == FlowState::steady) {
    s += "\nVerdict: **not applicable** — one species (a control run): segregation, q and the "
         "PDE comparison need small and large particles.\n";
  } else {
    s += fmt::format("\nVerdict: **fail** — no comparison: the flow is {}.\n", flow_state_name(a.state));
  }
  return s;
}

void write_report(const std::string& dir, const std::string& summary, const std::string& run_file,
                  bool quiet, bool plots) {
  std::filesystem::create_directories(dir);
  write_text_file(dir + "/summary.md", summary);
  // A reused folder's plots are the last run's: without new ones they go, beside a new summary.
  if (!(plots && run_plot_script("plot_report.py", {run_file, dir}, dir, quiet))) remove_plots(dir);
}

}  // namespace sift::coupling
