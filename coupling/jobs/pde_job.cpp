// `sift pde`: only the [pde] part of a case, with the errors against an exact solution.
#include <fmt/core.h>

#include <optional>

#include "sift/continuum/solve.hpp"
#include "sift/coupling/io/run_file.hpp"
#include "sift/coupling/jobs.hpp"
#include "sift/coupling/pde_output.hpp"
#include "sift/error.hpp"
#include "sift/progress.hpp"

namespace sift::coupling {

int run_pde_job(const Case& c, const JobOptions& o) {
  RunFile out(o.output, o.force);
  out.write_header(c);

  Progress progress(Progress::detect_style(o.quiet));
  progress.begin("pde", 0.0, c.units.to_user(c.pde.t_end, Dim::time));
  continuum::PdeSolution sol;
  try {
    sol = continuum::solve(c.pde, [&](double t) { progress.update(c.units.to_user(t, Dim::time)); });
  } catch (const std::invalid_argument& e) {
    throw ConfigError(c.path, 0, "pde", "", e.what(), "");
  }
  progress.finish();

  const auto exact = continuum::exact_solution_for(c.pde);
  std::optional<continuum::PdeErrors> errors;
  if (exact) errors = continuum::errors_against(sol, *exact, c.pde.h);
  write_pde_group(out.root(), c.pde, c.units, sol, errors);
  out.commit();

  std::FILE* f = o.out;
  fmt::print(f, "pde: {} cells, {}, {}, {:.3f} s wall, {} rhs evaluations\n", c.pde.cells,
             sol.scheme, sol.integrator, sol.wall_seconds, sol.rhs_evaluations);
  if (exact) {
    fmt::print(f, "exact solution {}\n", exact->description());
    fmt::print(f, "{:>12} {:>12} {:>12} {:>12}\n", "t", "L1", "Linf", "mass");
    for (int k = 0; k < sol.nt(); ++k) {
      const bool valid = sol.t[k] >= exact->valid_from();
      fmt::print(f, "{:>12.6g} {:>12.4e} {:>12.4e} {:>12.4e}{}\n",
                 c.units.to_user(sol.t[k], Dim::time), errors->l1[k], errors->linf[k],
                 errors->mass[k], valid ? "" : "  (before the exact solution applies)");
    }
  } else {
    fmt::print(f, "no exact solution for this case; mass error only\n");
    fmt::print(f, "{:>12} {:>12}\n", "t", "mass");
    for (int k = 0; k < sol.nt(); ++k)
      fmt::print(f, "{:>12.6g} {:>12.4e}\n", c.units.to_user(sol.t[k], Dim::time),
                 continuum::mass_error(sol.row(k), sol.row(0)));
  }
  fmt::print(f, "wrote {}\n", out.path());
  return 0;
}

}  // namespace sift::coupling
