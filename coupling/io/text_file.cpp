#include "sift/coupling/io/text_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "sift/coupling/io/durable_rename.hpp"
#include "sift/error.hpp"
#include "sift/h5/h5.hpp"

namespace sift::coupling {

void write_text_file(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) {
    // A path that cannot be written is bad input (exit 2); a full disk is a failed write.
    const int e = errno;
    if (e == ENOSPC || e == EDQUOT || e == EIO || e == EFBIG)
      throw h5::WriteError(path, "", std::string("cannot write: ") + std::strerror(e));
    throw IoError(path, "", std::string("cannot write: ") + std::strerror(e));
  }
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    const int e = written ? errno : write_errno;
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw h5::WriteError(path, "", std::string("cannot write: ") + std::strerror(e));
  }
  // Synced and renamed as the run file and the checkpoints are: whole under its name or absent.
  try {
    durable_rename(tmp, path, "the file");
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

}  // namespace sift::coupling
