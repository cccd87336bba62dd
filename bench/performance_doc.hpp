#pragma once
// Each benchmark owns one section of docs/performance.md, between
// <!-- BEGIN name --> and <!-- END name -->; rerunning it replaces only that section.
#include <fstream>
#include <sstream>
#include <string>

namespace sift::bench {

inline void update_performance_section(const std::string& name, const std::string& markdown) {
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
