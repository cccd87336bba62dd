#include <fmt/core.h>

#include "commands/commands.hpp"
#include "commands/exit_codes.hpp"
#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/case/case_summary.hpp"
#include "sift/coupling/lammps/lammps_dem.hpp"

namespace sift::cli {

int check_command(const std::string& case_path, const std::vector<std::string>& sets, std::FILE* out) {
  const auto c = coupling::read_case(case_path, sets);
  // Where the case runs: a LAMMPS case needs lmp here (run and crosscheck ask the same).
  if (c.engine == coupling::DemEngine::lammps) coupling::lammps::require_lmp();
  coupling::EstimateHost host;
#if defined(__x86_64__)
  host.avx512 = __builtin_cpu_supports("avx512f");
#endif
  fmt::print(out, "# {}: valid\n{}\n{}", case_path, coupling::case_summary(c, host),
             coupling::format_case(c));
  return exit_ok;
}

int keys_command(std::FILE* out) {
  fmt::print(out, "{}", coupling::case_reference_markdown());
  return exit_ok;
}

}  // namespace sift::cli
