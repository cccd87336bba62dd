#pragma once
// A run file (DESIGN §8) that is never half-written under its final name: it is built as
// NAME.h5.partial, flushed at checkpoints (so an interrupted run leaves a readable file holding
// everything up to its last flush) and renamed to NAME.h5 only by commit().
#include <memory>
#include <string>

#include "sift/coupling/case/case.hpp"
#include "sift/coupling/io/output_lock.hpp"
#include "sift/h5/h5.hpp"

namespace sift::coupling {

// A file or folder beside a run file, named after it without its .h5: OUT.h5 and OUT both give
// OUT + suffix (the checkpoint, the report folder, the XDMF file, LAMMPS's work folder).
std::string beside_run_file(const std::string& run_file, const std::string& suffix);

class RunFile {
 public:
  // Refuses (IoError) to replace an existing `path` unless `force`. With `resume`, reopens the
  // existing NAME.h5.partial instead of starting a new one (IoError if it is missing). Holds the
  // output's lock (OutputLock) for its whole life, taking it before anything is touched unless
  // the caller passes the one it already holds for `path`; a writer holding it refuses this one.
  RunFile(std::string path, bool force, bool resume = false, OutputLock lock = {});
  RunFile(const RunFile&) = delete;
  RunFile& operator=(const RunFile&) = delete;

  // Root attributes: sift_version, git_commit, case_toml (the resolved case), created, run_id
  // (random, new for every run started; its checkpoints carry it too), and the unit scale factors
  // of an SI case.
  void write_header(const Case& c);
  // The file's run_id ("" for a file written before runs had one).
  std::string run_id() const;
  h5::Group root() const { return file_->root(); }
  void flush() const { file_->flush(); }
  // Flushes, closes and renames NAME.h5.partial to NAME.h5.
  void commit();

  const std::string& path() const { return path_; }
  const std::string& partial_path() const { return partial_; }
  bool resumed() const { return resumed_; }

 private:
  OutputLock lock_;  // first: released after the file is closed
  std::string path_, partial_;
  std::unique_ptr<h5::File> file_;
  bool committed_ = false;
  bool resumed_ = false;
};

// For a job that works long before it writes: checks that `path` can be written (and needs
// `force` if it exists) and takes its lock, to pass to RunFile later. IoError if not.
OutputLock claim_output(const std::string& path, bool force, const std::string& what = "-o");

// Current UTC time as ISO 8601, for the `created` attribute.
std::string utc_timestamp();

// Whether the run file at `path` was made from case `c`: its stored case, read again with c's
// thread count and [limits], resolves to c. The thread count is not part of a run's identity:
// another count changes the sums' order, which the chaotic dynamics turn into another but
// statistically equivalent realisation of the same flow; limits are no parameters (and a bound
// added since must not make an old run another case). A file whose case cannot be read is not
// of c. `analysis_without_pde_keys`: this case's DEM, run by a sift from before `sift run`
// honoured [pde]'s q, D, depth and initial state (DESIGN §6), whose analysis therefore ignored
// the ones that `c` gives.
enum class RunFileCase { same, other, analysis_without_pde_keys };
RunFileCase run_file_case(const std::string& path, const Case& c);

}  // namespace sift::coupling
