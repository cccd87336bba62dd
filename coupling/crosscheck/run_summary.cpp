#include "sift/coupling/crosscheck/run_summary.hpp"

#include <cmath>

#include "sift/error.hpp"
#include "sift/h5/h5.hpp"

namespace sift::coupling::crosscheck {

RunSummary read_run_summary(const std::string& run_file) {
  h5::File f(run_file, h5::File::Mode::read_only);
  const h5::Group root = f.root();
  for (const char* g : {"fit", "cg"})
    if (!root.exists(g)) throw IoError(run_file, std::string("/") + g, "missing: not a finished run");
  RunSummary r;
  const h5::Group fit = root.open_group("fit");
  if (fit.exists("steady")) {
    const h5::Group st = fit.open_group("steady");
    for (const char* k : {"B", "B_ls", "B_kin", "u_mean"})
      if (st.has_attr(k)) r.scalars[k] = {st.attr_double(k), st.attr_double(std::string(k) + "_se")};
  }
  for (const char* k : {"q_eq9", "q_wrel", "q_com", "q_pde_fit"}) {
    if (!fit.has_attr(k)) continue;
    r.scalars[k] = {fit.attr_double(k), fit.attr_double(std::string(k) + "_se")};
    r.spread_only[k] = std::string(k) == "q_com" || std::string(k) == "q_pde_fit";
  }

  // The steady window's profiles.
  const h5::Group cg = root.open_group("cg");
  const std::vector<double> z = cg.read_double("z"), steady = cg.read_double("steady");
  int k = -1;
  for (std::size_t w = 0; w < steady.size(); ++w)
    if (steady[w] > 0.5) k = static_cast<int>(w);
  if (k >= 0) {
    const std::size_t nz = z.size(), off = static_cast<std::size_t>(k) * nz;
    const auto phi = cg.read_double("phi");
    std::vector<bool> inside(nz);
    for (std::size_t i = 0; i < nz; ++i) inside[i] = phi[off + i] > inside_phi_min;
    auto profile = [&](const std::string& name, auto value, auto se) {
      Series s{z, std::vector<double>(nz), std::vector<double>(nz), inside};
      for (std::size_t i = 0; i < nz; ++i) s.value[i] = value(i), s.se[i] = se(i);
      r.series[name] = s;
    };
    const auto u = cg.read_double("velocity"), u_se = cg.read_double("velocity_se");
    profile("u(z)", [&](std::size_t i) { return u[3 * (off + i)]; },
            [&](std::size_t i) { return u_se[3 * (off + i)]; });
    const auto pl = cg.read_double("phi_l"), pl_se = cg.read_double("phi_l_se");
    profile("phi_l(z)", [&](std::size_t i) { return pl[off + i]; },
            [&](std::size_t i) { return pl_se[off + i]; });
    const auto sg = cg.read_double("stress"), sg_se = cg.read_double("stress_se");
    const auto sl = cg.read_double("stress_l"), sl_se = cg.read_double("stress_l_se");
    auto zz = [](const std::vector<double>& v, std::size_t node) { return v[9 * node + 8]; };
    profile("sigma_zz(z)", [&](std::size_t i) { return zz(sg, off + i); },
            [&](std::size_t i) { return zz(sg_se, off + i); });
    // f_l = s_l / s, its error by the delta method (the two errors taken as independent).
    profile("f_l(z) = sigma_zz^l / sigma_zz",
            [&](std::size_t i) { return zz(sl, off + i) / zz(sg, off + i); },
            [&](std::size_t i) {
              const double s = zz(sg, off + i), f = zz(sl, off + i) / s;
              return std::hypot(zz(sl_se, off + i), f * zz(sg_se, off + i)) / std::fabs(s);
            });
  }

  // The history of the centres of mass over the transient windows.
  if (fit.exists("com_l") && fit.exists("t")) {
    const auto t = fit.read_double("t"), l = fit.read_double("com_l"), s = fit.read_double("com_s");
    const auto l_se = fit.read_double("com_l_se"), s_se = fit.read_double("com_s_se");
    Series h{t, std::vector<double>(t.size()), std::vector<double>(t.size()),
             std::vector<bool>(t.size(), true)};
    for (std::size_t i = 0; i < t.size(); ++i) {
      h.value[i] = l[i] - s[i];
      h.se[i] = std::hypot(l_se[i], s_se[i]);
    }
    r.series["zbar_l - zbar_s (t)"] = h;
  }
  return r;
}

}  // namespace sift::coupling::crosscheck
