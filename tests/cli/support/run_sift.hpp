#pragma once
// Runs the built `sift` executable and captures its exit status and combined output.
#include <string>

struct SiftResult {
  int status = -1;
  std::string output;
};

SiftResult run_sift(const std::string& args);
