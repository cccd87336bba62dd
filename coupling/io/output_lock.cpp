#include "sift/coupling/io/output_lock.hpp"

#include <fcntl.h>
#include <fmt/core.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "sift/error.hpp"

namespace sift::coupling {

namespace fs = std::filesystem;

namespace {

// The PID the holder wrote into the lock file ("" while it has not written it yet).
std::string holder_pid(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return "";
  std::string s(buf, static_cast<std::size_t>(n));
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) return "";
  return s;
}

}  // namespace

OutputLock::OutputLock(std::string output)
    : output_(std::move(output)), lock_path_(output_ + ".lock") {
  // The holder removes OUT.lock when it is done; one that opened the old file just before that
  // would lock a file no longer under that name, so it checks and tries again.
  for (int attempt = 0; attempt < 50; ++attempt) {
    const int fd = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw IoError(lock_path_, "",
                    fmt::format("cannot create the lock file of output {}: {}", output_,
                                std::strerror(errno)));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      if (err != EWOULDBLOCK) {
        ::close(fd);
        throw IoError(lock_path_, "", fmt::format("cannot lock: {}", std::strerror(err)));
      }
      std::string pid = holder_pid(fd);
      for (int i = 0; i < 20 && pid.empty(); ++i) {  // the holder writes it just after locking
        ::usleep(5000);
        pid = holder_pid(fd);
      }
      ::close(fd);
      throw IoError(output_, "",
                    fmt::format("is being written by another sift process ({}, holding {}); wait "
                                "for it to finish or stop it (--force does not override a "
                                "running writer)",
                                pid.empty() ? std::string("PID unknown") : "PID " + pid,
                                lock_path_));
    }
    struct stat held{}, named{};
    if (::fstat(fd, &held) != 0 || ::stat(lock_path_.c_str(), &named) != 0 ||
        held.st_ino != named.st_ino || held.st_dev != named.st_dev) {
      ::close(fd);  // removed (or replaced) by its previous holder meanwhile
      continue;
    }
    const std::string pid = fmt::format("{}\n", ::getpid());
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
      // The lock itself is held; only the PID for others' messages is missing.
    }
    fd_ = fd;
    return;
  }
  throw IoError(lock_path_, "", "cannot lock: the lock file keeps being replaced");
}

OutputLock::OutputLock(OutputLock&& o) noexcept
    : output_(std::move(o.output_)), lock_path_(std::move(o.lock_path_)), fd_(o.fd_) {
  o.fd_ = -1;
}

OutputLock& OutputLock::operator=(OutputLock&& o) noexcept {
  if (this != &o) {
    release();
    output_ = std::move(o.output_);
    lock_path_ = std::move(o.lock_path_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

void OutputLock::release() {
  if (fd_ < 0) return;
  ::unlink(lock_path_.c_str());  // while still locked: see the constructor
  ::close(fd_);
  fd_ = -1;
}

void check_output_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw IoError(path, "", fmt::format("{} names a directory; give a file path (e.g. {}/run.h5)",
                                        what, fs::path(path).lexically_normal().string()));
  if (const auto st = fs::status(path, ec); fs::exists(st) && !fs::is_regular_file(st))
    throw IoError(path, "", fmt::format("{} names a device, pipe or socket, not a regular file; "
                                        "give a file path (the output is written beside it and "
                                        "renamed over it)",
                                        what));
  fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) parent = ".";
  if (!fs::exists(parent, ec))
    throw IoError(path, "", fmt::format("{}: the folder {} does not exist", what, parent.string()));
  if (!fs::is_directory(parent, ec))
    throw IoError(path, "", fmt::format("{}: {} is not a directory", what, parent.string()));
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    throw IoError(path, "", fmt::format("{}: cannot write into the folder {}: {}", what,
                                        parent.string(), std::strerror(errno)));
  // A name the file system refuses would otherwise surface only when the file is made, after
  // the work (the checkpoint's temporary name is the longest).
  const long name_max = ::pathconf(parent.c_str(), _PC_NAME_MAX);
  const std::size_t name = fs::path(path).filename().string().size();
  if (name_max > 0 && name > static_cast<std::size_t>(name_max))
    throw IoError(path, "", fmt::format("{}: the file name is {} bytes, longer than the {} this "
                                        "file system allows; give a shorter -o",
                                        what, name, name_max));
}

void check_output_not_input(const std::string& output, const std::vector<std::string>& inputs) {
  for (const std::string& written : {output, output + ".partial", output + ".lock"})
    for (const std::string& in : inputs) {
      std::error_code ec;
      if (!in.empty() && fs::equivalent(written, in, ec))
        throw IoError(output, "",
                      fmt::format("-o would write over an input ({}{}): give another -o",
                                  in, written == output ? "" : fmt::format(", as {}", written)));
    }
}

void check_output_dir(const std::string& path, const std::string& what) {
  std::error_code ec;
  fs::path p = fs::path(path);
  if (fs::exists(p, ec) && !fs::is_directory(p, ec))
    throw IoError(path, "", fmt::format("{} names an existing file that is not a directory; give "
                                        "a folder (it is created if missing)", what));
  // The nearest existing ancestor must be a directory we may create folders in.
  fs::path q = p;
  while (!q.empty() && !fs::exists(q, ec)) q = q.parent_path();
  if (q.empty()) q = ".";
  if (!fs::is_directory(q, ec))
    throw IoError(path, "", fmt::format("{}: {} is not a directory", what, q.string()));
  if (::access(q.c_str(), W_OK | X_OK) != 0)
    throw IoError(path, "", fmt::format("{}: cannot write into {}: {}", what, q.string(),
                                        std::strerror(errno)));
}

}  // namespace sift::coupling
