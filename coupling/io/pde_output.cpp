#include "sift/coupling/io/pde_output.hpp"

namespace sift::coupling {

void write_pde_group(const h5::Group& root, const continuum::PdeParams& params, const Units& units,
                     const continuum::PdeSolution& solution,
                     const std::optional<continuum::PdeErrors>& errors) {
  const auto nt = static_cast<std::uint64_t>(solution.nt());
  const auto nz = static_cast<std::uint64_t>(solution.nz());
  auto scaled = [&](std::vector<double> v, Dim d) {
    for (double& x : v) x = units.to_user(x, d);
    return v;
  };
  const h5::Group pde = root.require_group("pde");
  pde.write("t", scaled(solution.t, Dim::time));
  pde.write("z", scaled(solution.z, Dim::length));
  pde.write("phi", solution.phi, {nt, nz});
  pde.set_attr("q", units.to_user(params.q, Dim::velocity));
  pde.set_attr("D", units.to_user(params.D, Dim::diffusivity));
  pde.set_attr("h", units.to_user(params.h, Dim::length));
  pde.set_attr("model", params.D > 0 || !params.D_profile.empty() ? "gray-chugunov" : "gray-thornton");
  pde.set_attr("scheme", solution.scheme);
  pde.set_attr("integrator", solution.integrator);
  pde.set_attr("cells", static_cast<std::int64_t>(params.cells));
  pde.set_attr("rtol", params.rtol);
  pde.set_attr("atol", params.atol);
  pde.set_attr("wall_seconds", solution.wall_seconds);
  pde.set_attr("rhs_evaluations", static_cast<std::int64_t>(solution.rhs_evaluations));
  pde.set_attr("q_profile", params.q_profile.empty() ? "constant" : "profile");
  if (!errors) return;
  pde.write("exact/phi", errors->exact_phi, {nt, nz});
  pde.write("error/l1", errors->l1);
  pde.write("error/linf", errors->linf);
  pde.write("error/mass", errors->mass);
}

}  // namespace sift::coupling
