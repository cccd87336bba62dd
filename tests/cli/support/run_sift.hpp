#pragma once
// Runs the built `sift` executable and captures its exit status and combined output.
#include <filesystem>
#include <string>

struct SiftResult {
  int status = -1;
  std::string output;
};

SiftResult run_sift(const std::string& args);
// run_sift with a time limit (status 124 when it ran out): a check that comes only after a run
// shows up as a failure, not as a hung test.
SiftResult run_sift_within(int seconds, const std::string& args);
// Any shell command, its stdout and stderr together; status -1 when killed by a signal.
SiftResult run_command(const std::string& shell_command);
// Whether text contains part.
inline bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}
// A file's whole contents.
std::string slurp(const std::filesystem::path& p);

// cases/NAME of the source tree.
std::string case_path(const std::string& name);
// An empty scratch folder under the temp directory, unique to this process.
std::filesystem::path scratch_dir(const std::string& name);
