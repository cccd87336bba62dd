#include <fmt/core.h>

#include "commands/commands.hpp"
#include "commands/exit_codes.hpp"

namespace sift::cli {

namespace {

int report(const coupling::CgResult& r, std::FILE* out) {
  fmt::print(out, "cg: {} of {} {} frames sampled into {} windows; wrote {}\n", r.used, r.frames,
             r.source, r.windows, r.output);
  return exit_ok;
}

}  // namespace

int cg_command(const std::string& run_file, const std::vector<std::string>& sets,
               const coupling::OutputOptions& o, std::FILE* out) {
  return report(coupling::coarse_grain_stored(run_file, sets, o), out);
}

int cg_from_command(const coupling::ForeignRun& run, const coupling::OutputOptions& o, std::FILE* out) {
  return report(coupling::coarse_grain_foreign(run, o), out);
}

}  // namespace sift::cli
