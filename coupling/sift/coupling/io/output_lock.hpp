#pragma once
// One writer per output. Whoever writes OUT (its OUT.partial, its checkpoint, its report) first
// takes an advisory lock (flock) on the side file OUT.lock, and holds it until it is done, so a
// second `sift run ... -o OUT` is refused before it can truncate anything; --force does not
// override a live lock. The lock vanishes with the process that held it, so a run that was
// killed leaves nothing that blocks the next one (its stale OUT.lock is simply locked anew).
#include <string>
#include <vector>

namespace sift::coupling {

class OutputLock {
 public:
  OutputLock() = default;
  // Locks OUT.lock, writing this process's PID into it. Throws IoError naming OUT and the other
  // process's PID when another process holds it, or naming OUT.lock when it cannot be created.
  explicit OutputLock(std::string output);
  OutputLock(OutputLock&& o) noexcept;
  OutputLock& operator=(OutputLock&& o) noexcept;
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  ~OutputLock() { release(); }
  // Removes OUT.lock and drops the lock.
  void release();

  bool held() const { return fd_ >= 0; }
  const std::string& output() const { return output_; }
  const std::string& lock_path() const { return lock_path_; }

 private:
  std::string output_, lock_path_;
  int fd_ = -1;
};

// Checks, before any work starts, that `path` can be written as an output file: not a
// directory, in a folder that exists and is writable. `what` names the option ("-o").
// Throws IoError naming the path and the problem.
// An existing path that is not a regular file (a device, a pipe) is refused too: the output is
// written beside it and renamed over it, which --force must not do to /dev/null.
void check_output_file(const std::string& path, const std::string& what);
// Refuses a run file `output` when it, or a file written beside it (.partial, .lock), is one of
// `inputs` (the same file, by device and inode): --force would replace an input with the output
// (sift cg RUN.h5 -o RUN.h5 --force lost the run's frames; sift pde CASE -o CASE, the case).
void check_output_not_input(const std::string& output, const std::vector<std::string>& inputs);
// The same for an output folder (created if missing): not an existing non-directory, and the
// nearest existing ancestor a writable directory.
void check_output_dir(const std::string& path, const std::string& what);

}  // namespace sift::coupling
