// Temporary: the jobs whose layers have not landed yet.
#include "sift/coupling/jobs.hpp"
#include "sift/error.hpp"

namespace sift::coupling {
int run_case_job(const Case&, const JobOptions&) {
  throw ConfigError("", 0, "", "", "sift run: the chute pipeline is not available yet", "");
}
int run_cg_job(const std::string&, const std::vector<std::string>&, const JobOptions&) {
  throw ConfigError("", 0, "", "", "sift cg: not available yet", "");
}
int run_sweep_job(const std::string&, int, char**) {
  throw ConfigError("", 0, "", "", "sift sweep: not available yet", "");
}
}  // namespace sift::coupling
