#include <fmt/core.h>

#include "commands/commands.hpp"
#include "commands/exit_codes.hpp"

namespace sift::cli {

int crosscheck_command(const coupling::CrosscheckOptions& o, std::FILE* out) {
  const coupling::CrosscheckResult r = coupling::run_crosscheck(o);
  fmt::print(out, "{}", r.report);
  return r.agree ? exit_ok : exit_verdict;
}

}  // namespace sift::cli
