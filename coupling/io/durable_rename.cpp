#include "sift/coupling/io/durable_rename.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "sift/h5/h5.hpp"

namespace sift::coupling {
namespace {

// 0, or the errno of the open or the fsync.
int sync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return errno;
  const int e = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return e;
}

}  // namespace

void durable_rename(const std::string& from, const std::string& to, const std::string& what) {
  if (const int e = sync_path(from, O_RDONLY))
    throw h5::WriteError(from, "", "cannot sync " + what + " to disk: " + std::strerror(e));
  std::error_code ec;
  std::filesystem::rename(from, to, ec);
  if (ec) throw h5::WriteError(from, "", "cannot rename " + what + " to " + to + ": " + ec.message());
  // The folder's entry: without it the rename may be lost in a crash even though the data is on
  // disk. Some file systems refuse fsync on a directory (EINVAL); the rename has happened then.
  std::filesystem::path dir = std::filesystem::path(to).parent_path();
  if (dir.empty()) dir = ".";
  if (const int e = sync_path(dir.string(), O_RDONLY | O_DIRECTORY); e != 0 && e != EINVAL)
    throw h5::WriteError(to, "", "cannot sync the folder of " + what + " to disk: " +
                                     std::strerror(e));
}

}  // namespace sift::coupling
