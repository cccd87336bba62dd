#include <fmt/core.h>

#include "commands/commands.hpp"
#include "commands/exit_codes.hpp"

namespace sift::cli {

int run_command(const coupling::Case& c, const coupling::RunCaseOptions& o, std::FILE* out) {
  const coupling::CaseResult run = coupling::run_case(c, o);
  fmt::print(out, "{}", run.summary);
  return run.pass ? exit_ok : exit_verdict;
}

}  // namespace sift::cli
