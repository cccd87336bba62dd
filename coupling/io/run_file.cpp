#include "sift/coupling/io/run_file.hpp"

#include <fmt/core.h>

#include <ctime>
#include <filesystem>
#include <random>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/case/case_schema.hpp"
#include "sift/coupling/io/durable_rename.hpp"
#include "sift/error.hpp"
#include "sift/version.hpp"

namespace sift::coupling {

namespace fs = std::filesystem;

std::string utc_timestamp() {
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

RunFile::RunFile(std::string path, bool force, bool resume, OutputLock lock)
    : lock_(lock.held() ? std::move(lock) : (check_output_file(path, "the output"), OutputLock(path))),
      path_(std::move(path)),
      partial_(path_ + ".partial") {
  if (fs::exists(path_) && !force)
    throw IoError(path_, "", "exists; pass --force to overwrite it");
  if (resume) {
    if (!fs::exists(partial_))
      throw IoError(partial_, "",
                    "missing: --resume continues this file of the interrupted run and cannot "
                    "without it (the checkpoint holds no root attributes or earlier frames); "
                    "start over with --force");
    file_ = std::make_unique<h5::File>(partial_, h5::File::Mode::read_write);
    resumed_ = true;
  } else {
    file_ = std::make_unique<h5::File>(partial_, h5::File::Mode::create_truncate);
  }
}

OutputLock claim_output(const std::string& path, bool force, const std::string& what) {
  check_output_file(path, what);
  if (fs::exists(path) && !force) throw IoError(path, "", "exists; pass --force to overwrite it");
  return OutputLock(path);
}

void RunFile::write_header(const Case& c) {
  const h5::Group r = root();
  r.set_attr("sift_version", sift::version);
  r.set_attr("git_commit", sift::git_commit);
  r.set_attr("case_toml", format_case(c));
  r.set_attr("created", utc_timestamp());
  // Ties the file to its checkpoints: `-o X` and `-o X.h5` share X.ckpt.h5, so another run could
  // replace the checkpoint of this one's .partial, and a resume would join two runs' data.
  std::random_device entropy;
  r.set_attr("run_id", fmt::format("{:08x}{:08x}", entropy(), entropy()));
  r.set_attr("units", c.units.si ? "SI" : "scaled");
  // Scale factors from scaled to output units (1 for a scaled case).
  r.set_attr("length_scale", c.units.length());
  r.set_attr("time_scale", c.units.time());
  r.set_attr("mass_scale", c.units.mass());
}

std::string RunFile::run_id() const {
  const h5::Group r = root();
  return r.has_attr("run_id") ? r.attr_string("run_id") : std::string();
}

void RunFile::commit() {
  file_->flush();
  file_->close();
  // Synced before the rename: after a crash the final name holds the complete file or nothing.
  durable_rename(partial_, path_, "the run file");
  committed_ = true;
}

std::string beside_run_file(const std::string& run_file, const std::string& suffix) {
  std::string p = run_file;
  if (p.size() > 3 && p.ends_with(".h5")) p.resize(p.size() - 3);
  return p + suffix;
}

RunFileCase run_file_case(const std::string& path, const Case& c) {
  h5::File f(path, h5::File::Mode::read_only);
  const h5::Group root = f.root();
  if (!root.has_attr("case_toml")) return RunFileCase::other;
  try {
    const std::string text = root.attr_string("case_toml");
    std::vector<std::string> as_now = {"dem.threads=" + std::to_string(c.dem.threads)};
    for (const KeySpec& spec : case_schema())
      if (spec.key.starts_with("limits.")) as_now.push_back(spec.key + "=" + spec.get(c));
    const Case stored = read_case_text(upgraded_case_text(text), path, as_now);
    const std::string stored_case = comparable_case_text(format_case(stored));
    const std::string now = format_case(c);
    if (stored_case == comparable_case_text(now)) return RunFileCase::same;
    // A file made before sift run honoured [pde]'s q, D, depth and initial state holds an analysis
    // without them (upgraded_case_text read them as not given): not this case's where it gives
    // them, though everything else is.
    if (!text.starts_with(case_text_marker) &&
        stored_case == comparable_case_text(without_run_ignored_pde_keys(now)))
      return RunFileCase::analysis_without_pde_keys;
    return RunFileCase::other;
  } catch (const ConfigError&) {
    return RunFileCase::other;
  }
}

}  // namespace sift::coupling
