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
  fmt::print(out, "# {}: valid\n{}\n{}", case_path, coupling::case_summary(c, coupling::this_host()),
             coupling::format_case(c));
  return exit_ok;
}

int keys_command(std::FILE* out) {
  fmt::print(out, "{}", coupling::case_reference_markdown());
  return exit_ok;
}

}  // namespace sift::cli
