#include "cli/support/run_sift.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>

SiftResult run_sift(const std::string& args) {
  return run_command(std::string("CI=true ") + SIFT_EXE + " " + args + " 2>&1");
}

SiftResult run_sift_within(int seconds, const std::string& args) {
  return run_command("CI=true timeout " + std::to_string(seconds) + " " + SIFT_EXE + " " + args +
                     " 2>&1");
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

SiftResult run_command(const std::string& cmd) {
  SiftResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string case_path(const std::string& name) { return std::string(SIFT_SOURCE_DIR) + "/cases/" + name; }

std::filesystem::path scratch_dir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path d = fs::temp_directory_path() / ("sift_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
