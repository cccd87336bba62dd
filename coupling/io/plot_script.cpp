#include "sift/coupling/io/plot_script.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string_view>

#include "sift/coupling/io/text_file.hpp"

namespace sift::coupling {

namespace fs = std::filesystem;

namespace {
// Single-quoted for /bin/sh: a quote inside becomes '\''.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// The files the previous plot run moved into a folder, one name per line.
constexpr const char* manifest_name = ".sift-plots";

std::set<std::string> read_manifest(const fs::path& dir) {
  std::set<std::string> names;
  std::ifstream in(dir / manifest_name);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line.find('/') == std::string::npos) names.insert(line);
  return names;
}
}  // namespace

void remove_plots(const std::string& out_dir) {
  const fs::path dir(out_dir);
  std::error_code ec;
  for (const std::string& name : read_manifest(dir)) fs::remove(dir / name, ec);
  fs::remove(dir / manifest_name, ec);
}

bool run_plot_script(const std::string& script, const std::vector<std::string>& args,
                     const std::string& out_dir, bool quiet) {
  return run_plot_script_at(std::string(SIFT_SCRIPTS_DIR) + "/" + script, args, out_dir, quiet);
}

bool run_plot_script_at(const std::string& path, const std::vector<std::string>& args,
                        const std::string& out_dir, bool quiet) {
  const std::string python = "/usr/bin/python3";
  if (!fs::exists(python) || !fs::exists(path)) {
    if (!quiet) fmt::print(stderr, "plots skipped: needs {} and {}\n", python, path);
    return false;
  }
  // The script writes into a staging folder beside the plots, whose files replace the plots only
  // once it has succeeded: a full disk left truncated PNGs that looked like a complete report.
  const fs::path dir(out_dir);
  const fs::path staging = dir / fmt::format(".plots.partial-{}", ::getpid());
  std::error_code ec;
  fs::remove_all(staging, ec);
  fs::create_directories(staging, ec);
  std::string cmd = "MPLBACKEND=Agg " + python + " " + shell_quote(path);
  for (const auto& a : args) {
    cmd += ' ';
    cmd += shell_quote(a == out_dir ? staging.string() : a);
  }
  cmd += " 2>&1";
  std::string output;
  int status = -1;
  if (!ec) {
    if (FILE* p = ::popen(cmd.c_str(), "r")) {
      char buf[4096];
      while (std::fgets(buf, sizeof buf, p)) output += buf;
      status = ::pclose(p);
    }
  }
  auto failed = [&](const std::string& why) {
    fs::remove_all(staging, ec);
    if (!quiet) fmt::print(stderr, "plots not written: {}; the results themselves are complete\n", why);
    return false;
  };
  if (ec) return failed(fmt::format("cannot make {}: {}", staging.string(), ec.message()));
  if (status != 0) {
    // The script's last line says why (a missing module, a full disk).
    std::string_view last = output;
    while (!last.empty() && last.back() == '\n') last.remove_suffix(1);
    last.remove_prefix(last.rfind('\n') + 1);  // npos + 1 == 0: a single line stays whole
    const bool missing = output.find("ModuleNotFoundError") != std::string::npos ||
                         output.find("ImportError") != std::string::npos;
    return failed(fmt::format("{} failed: {}{}", path, last.empty() ? "no output" : last,
                              missing ? " (install python3-matplotlib and python3-h5py: "
                                        "scripts/install-deps)"
                                      : ""));
  }
  // Moved in (rename: no copy can fail half-way); plots an earlier run left that this one did
  // not make are removed, so that a report never mixes two runs' figures. The manifest is
  // written (whole, checked) before the move with the old plots and the new ones, so that a
  // failure anywhere leaves it listing every plot in the folder; after it, with the new ones.
  std::set<std::string> made;
  for (const auto& e : fs::directory_iterator(staging, ec)) made.insert(e.path().filename().string());
  const std::set<std::string> before = read_manifest(dir);
  auto write_manifest = [&](const std::set<std::string>& names) {
    std::string text;
    for (const std::string& name : names) text += name + "\n";
    write_text_file((dir / manifest_name).string(), text);
  };
  try {
    std::set<std::string> both = before;
    both.insert(made.begin(), made.end());
    write_manifest(both);
  } catch (const std::exception& e) {
    return failed(e.what());
  }
  for (const std::string& name : made) {
    fs::rename(staging / name, dir / name, ec);
    if (ec) return failed(fmt::format("cannot move {} into {}: {}", name, dir.string(), ec.message()));
  }
  for (const std::string& old : before)
    if (!made.count(old)) fs::remove(dir / old, ec);
  fs::remove_all(staging, ec);
  try {
    write_manifest(made);
  } catch (const std::exception&) {
    // It still lists the old plots as well, which are gone: harmless.
  }
  // The script named the staging folder, which is gone.
  for (std::size_t at = output.find(staging.string()); at != std::string::npos;
       at = output.find(staging.string(), at + dir.string().size()))
    output.replace(at, staging.string().size(), dir.string());
  if (!quiet && !output.empty()) fmt::print(stderr, "{}", output);
  return true;
}

}  // namespace sift::coupling
