#pragma once
// What every workflow that writes a run file is told about it. A workflow (coupling/workflows/)
// does what one `sift` command does and returns what it found; it shows progress on stderr but
// prints no results and picks no exit code: that is the command line's work (apps/commands/).
// Bad input throws ConfigError or IoError, a failed run SimulationError.
#include <string>

namespace sift::coupling {

struct OutputOptions {
  std::string output;  // run file path (NAME.h5)
  bool force = false;  // overwrite an existing output
  bool quiet = false;  // no progress line
};

}  // namespace sift::coupling
