#include "sift/coupling/io/cg_output.hpp"

#include "sift/cg/kernels/kernel.hpp"

namespace sift::coupling {

double cg_field_scale(const std::string& name, const Units& u) {
  const double L = u.length(), T = u.time(), M = u.mass();
  if (name.rfind("rho", 0) == 0) return M / (L * L * L);
  if (name.rfind("velocity", 0) == 0) return L / T;
  if (name.find("stress") != std::string::npos) return M / (L * T * T);
  if (name.rfind("beta", 0) == 0) return M / (L * L * T * T);
  return 1.0;  // phi
}

void write_cg_group(const h5::Group& root, const cg::CgParams& params, const Units& units,
                    const std::vector<cg::CgWindowResult>& windows) {
  const h5::Group g = root.require_group("cg");
  const auto nw = static_cast<std::uint64_t>(windows.size());
  if (nw == 0) return;
  const auto& z = windows.front().mean.z;
  const auto nz = static_cast<std::uint64_t>(z.size());
  std::vector<double> zs(z), t0, t1, steady, samples;
  for (double& v : zs) v = units.to_user(v, Dim::length);
  for (const auto& w : windows) {
    t0.push_back(units.to_user(w.window.t0, Dim::time));
    t1.push_back(units.to_user(w.window.t1, Dim::time));
    steady.push_back(w.window.steady ? 1.0 : 0.0);
    samples.push_back(static_cast<double>(w.samples));
  }
  g.write("z", zs);
  g.write("t0", t0);
  g.write("t1", t1);
  g.write("steady", steady);
  g.write("samples", samples);
  g.set_attr("kernel", cg::with_kernel(params.kernel, params.width,
                                       [](const auto& k) { return std::string(k.name); }));
  g.set_attr("width", units.to_user(params.width, Dim::length));
  g.set_attr("cutoff", units.to_user(cg::kernel_cutoff(params.kernel, params.width), Dim::length));
  g.set_attr("split", params.split == cg::StressSplit::branch ? "branch" : "equal");
  g.set_attr("blocks", static_cast<std::int64_t>(params.blocks));
  // One dataset per field: gather the windows' arrays by name.
  struct Gathered {
    int components;
    std::vector<double> mean, se;
  };
  std::vector<std::pair<std::string, Gathered>> fields;
  for (const auto& w : windows) {
    std::size_t n = 0;
    cg::for_each_field(w.mean, [&](const std::string& name, int comps, const std::vector<double>& data) {
      if (fields.size() <= n) fields.push_back({name, Gathered{comps, {}, {}}});
      auto& dst = fields[n].second.mean;
      dst.insert(dst.end(), data.begin(), data.end());
      ++n;
    });
    n = 0;
    cg::for_each_field(w.se, [&](const std::string&, int, const std::vector<double>& data) {
      auto& dst = fields[n].second.se;
      dst.insert(dst.end(), data.begin(), data.end());
      ++n;
    });
  }
  for (auto& [name, f] : fields) {
    const double s = cg_field_scale(name, units);
    for (double& v : f.mean) v *= s;
    for (double& v : f.se) v *= s;
    h5::Dims dims{nw, nz};
    if (f.components == 3) dims.push_back(3);
    if (f.components == 9) dims.insert(dims.end(), {3, 3});
    g.write(name, f.mean, dims);
    if (f.se.size() == f.mean.size()) g.write(name + "_se", f.se, dims);
  }
}

}  // namespace sift::coupling
