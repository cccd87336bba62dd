#pragma once
// Each benchmark owns one section of docs/performance.md, between
// <!-- BEGIN name --> and <!-- END name -->; rerunning it with --write-docs replaces only that
// section. Without --write-docs a benchmark prints its table and leaves the checkout alone.
#include <fmt/core.h>

#include "bench_cli.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

namespace sift::bench {

// Set by --write-docs (see take_write_docs_flag).
inline bool& write_docs() {
  static bool on = false;
  return on;
}

// Removes --write-docs from argv (so each benchmark's own option parsing never sees it).
inline void take_write_docs_flag(int& argc, char** argv) {
  if (take_flag(argc, argv, "--write-docs")) write_docs() = true;
}

inline void update_performance_section(const std::string& name, const std::string& markdown) {
  if (!write_docs()) {
    fmt::print("\n{}\n(docs/performance.md unchanged: --write-docs writes this table there)\n",
               markdown);
    return;
  }
  const std::string path = std::string(SIFT_SOURCE_DIR) + "/docs/performance.md";
  std::string text;
  {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  if (text.empty()) text = "# Performance\n\nTables written by the programs in bench/.\n";
  const std::string begin = "<!-- BEGIN " + name + " -->";
  const std::string end = "<!-- END " + name + " -->";
  const std::string block = begin + "\n" + markdown + (markdown.ends_with('\n') ? "" : "\n") + end;
  const auto b = text.find(begin);
  const auto e = text.find(end);
  if (b != std::string::npos && e != std::string::npos && e > b) {
    text.replace(b, e + end.size() - b, block);
  } else {
    text += "\n" + block + "\n";
  }
  std::ofstream(path) << text;
}

}  // namespace sift::bench
