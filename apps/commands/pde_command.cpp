#include <fmt/core.h>

#include "commands/commands.hpp"
#include "commands/exit_codes.hpp"
#include "sift/continuum/error_norms.hpp"
#include "sift/coupling/workflows/solve_pde_case.hpp"

namespace sift::cli {

int pde_command(const coupling::Case& c, const coupling::OutputOptions& o, std::FILE* out) {
  std::FILE* f = out;
  const coupling::PdeResult r = coupling::solve_pde_case(c, o);
  const auto& sol = r.solution;
  const auto t_user = [&](double t) { return c.units.to_user(t, coupling::Dim::time); };
  fmt::print(f, "pde: {} cells, {}, {}, {:.3f} s wall, {} rhs evaluations\n", c.pde.cells,
             sol.scheme, sol.integrator, sol.wall_seconds, sol.rhs_evaluations);
  if (r.exact) {
    fmt::print(f, "exact solution {}\n", r.exact->description());
    fmt::print(f, "{:>12} {:>12} {:>12} {:>12}\n", "t", "L1", "Linf", "mass");
    for (int k = 0; k < sol.nt(); ++k) {
      const bool valid = r.exact->applies_at(sol.t[k]);
      fmt::print(f, "{:>12.6g} {:>12.4e} {:>12.4e} {:>12.4e}{}\n", t_user(sol.t[k]),
                 r.errors->l1[k], r.errors->linf[k], r.errors->mass[k],
                 valid ? "" : "  (before the exact solution applies)");
    }
  } else {
    fmt::print(f, "no exact solution for this case; mass error only\n");
    fmt::print(f, "{:>12} {:>12}\n", "t", "mass");
    for (int k = 0; k < sol.nt(); ++k)
      fmt::print(f, "{:>12.6g} {:>12.4e}\n", t_user(sol.t[k]),
                 continuum::mass_error(sol.row(k), sol.row(0)));
  }
  fmt::print(f, "wrote {}\n", r.output);
  return exit_ok;
}

}  // namespace sift::cli
