#include "sift/coupling/workflows/solve_pde_case.hpp"

#include <fmt/core.h>

#include <cmath>
#include <stdexcept>

#include "sift/coupling/case/profile_file.hpp"
#include "sift/coupling/io/output_lock.hpp"
#include "sift/coupling/io/pde_output.hpp"
#include "sift/coupling/io/run_file.hpp"
#include "sift/error.hpp"
#include "sift/progress.hpp"

namespace sift::coupling {

PdeResult solve_pde_case(const Case& c, const OutputOptions& o) {
  check_output_not_input(o.output, case_input_files(c));
  RunFile out(o.output, o.force);
  out.write_header(c);

  Progress progress(Progress::detect_style(o.quiet));
  progress.begin("pde", 0.0, c.units.to_user(c.pde.t_end, Dim::time));
  PdeResult r;
  try {
    r.solution =
        continuum::solve(c.pde, [&](double t) { progress.update(c.units.to_user(t, Dim::time)); });
  } catch (const std::invalid_argument& e) {
    throw ConfigError(c.path, 0, "pde", "", e.what(), "");
  }
  progress.finish();
  // No output that looks complete from a solve that went unstable.
  for (int k = 0; k < r.solution.nt(); ++k)
    for (double v : r.solution.row(k))
      if (!std::isfinite(v))
        throw std::runtime_error(fmt::format(
            "the PDE solution is not finite at t = {:.6g} (pde.scheme, pde.cells and the "
            "diffusivity make an unstable discretisation)",
            c.units.to_user(r.solution.t[k], Dim::time)));

  r.exact = continuum::exact_solution_for(c.pde);
  if (r.exact) r.errors = continuum::errors_against(r.solution, *r.exact, c.pde.h);
  write_pde_group(out.root(), c.pde, c.units, r.solution, r.errors);
  out.commit();
  r.output = out.path();
  return r;
}

}  // namespace sift::coupling
