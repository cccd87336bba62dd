#pragma once
// Checkpoints: the complete DEM state plus the pipeline's own progress, in NAME.ckpt.h5, written
// atomically (a temporary file renamed over the old checkpoint, so a crash while writing leaves
// the previous checkpoint intact).
#include <functional>
#include <string>

#include "sift/dem/state.hpp"
#include "sift/h5/h5.hpp"

namespace sift::coupling {

std::string checkpoint_path(const std::string& run_file_path);

// Any checkpoint: the resolved case text, the caller's groups (`body`), and a "complete" mark,
// written to a temporary file that is synced and renamed into place.
void write_checkpoint_file(const std::string& path, const std::string& case_toml,
                           const std::function<void(const h5::Group&)>& body);
// Reads one back (IoError if missing, incomplete or corrupted): the case text, then `body`.
// `start_over` is the advice in the corruption message: how the caller starts the run over.
inline const std::string start_over_with_force = "start over with --force";
void read_checkpoint_file(const std::string& path, std::string* case_toml,
                          const std::function<void(const h5::Group&)>& body,
                          const std::string& start_over = start_over_with_force);

// sift's engine: the DEM state. `extra` lets the caller add its own groups (e.g. coarse-graining accumulators) to the same
// file before it is renamed into place. A write that fails (h5::WriteError, e.g. a full disk)
// removes the temporary file and leaves the previous checkpoint as it was.
void write_checkpoint(const std::string& path, const dem::State& s, const std::string& case_toml,
                      const std::function<void(const h5::Group&)>& extra = {});

// Reads the DEM state; `extra` reads the caller's groups. Throws IoError if the file is missing
// or incomplete.
dem::State read_checkpoint(const std::string& path, std::string* case_toml = nullptr,
                           const std::function<void(const h5::Group&)>& extra = {},
                           const std::string& start_over = start_over_with_force);

// The keys whose values differ between two resolved case texts (format_case: `key = value`
// lines under [table] headers), as "dem.t_end = 200.0 (the checkpoint's case: 300.0); ...";
// empty when every key has the same value.
std::string case_changes(const std::string& checkpoint_case, const std::string& current_case);

}  // namespace sift::coupling
