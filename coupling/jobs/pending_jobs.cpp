// Temporary: the jobs whose layers have not landed yet.
#include "sift/coupling/jobs.hpp"
#include "sift/error.hpp"

namespace sift::coupling {
int run_sweep_job(const std::string&, int, char**) {
  throw ConfigError("", 0, "", "", "sift sweep: not available yet", "");
}
}  // namespace sift::coupling
