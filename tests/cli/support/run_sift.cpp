#include "cli/support/run_sift.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>

SiftResult run_sift(const std::string& args) {
  const std::string cmd = std::string("CI=true ") + SIFT_EXE + " " + args + " 2>&1";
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
