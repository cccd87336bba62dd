#pragma once
// A small owning layer over the HDF5 C API for sift's run files (DESIGN §8). Every hid_t lives
// in a move-only Handle; nothing outside common/h5 sees one. Errors become sift::IoError naming
// the file and the object. Datasets are written whole, with their shape given explicitly, so
// that an (nw x nz x 3 x 3) field is one call.
//
// Every HDF5 call that writes (create, write, flush, close) is checked where it happens: a
// failure (disk full, file-size limit, I/O error) throws WriteError naming the file, the object
// and HDF5's own reason (e.g. "errno = 28, No space left on device"). Opening a file for writing
// ignores SIGXFSZ, so that a file-size limit (ulimit -f) is such an error, not a kill.
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace sift::h5 {

// A write HDF5 could not carry out: the file is damaged from this point on and the run cannot go
// on. Deliberately not an IoError (bad input, exit status 2): a run that fails this way is a
// failed run (exit status 3).
class WriteError : public std::runtime_error {
 public:
  WriteError(std::string path, std::string object, std::string problem);
  const std::string& path() const { return path_; }
  const std::string& object() const { return object_; }

 private:
  std::string path_, object_;
};

using Dims = std::vector<std::uint64_t>;

class Handle {
 public:
  using Closer = int (*)(std::int64_t);
  Handle() = default;
  Handle(std::int64_t id, Closer close) : id_(id), close_(close) {}
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  void reset();
  // Closes now and returns HDF5's status (negative: the close, and so a pending write, failed).
  int close();
  std::int64_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  std::int64_t id_ = -1;
  Closer close_ = nullptr;
};

// A group (or the file's root group). Paths are relative to the group and may contain '/'.
class Group {
 public:
  Group() = default;
  Group(Handle h, std::string file, std::string path)
      : h_(std::move(h)), file_(std::move(file)), path_(std::move(path)) {}

  // Opens the group at `name`, creating it and any missing parents.
  Group require_group(const std::string& name) const;
  Group open_group(const std::string& name) const;
  bool exists(const std::string& name) const;
  std::vector<std::string> children() const;
  // FNV-1a over the names and stored values of every dataset below this group, in name order
  // (numeric datasets; the attributes are not part of it). Equal for equal contents whatever the
  // file's layout, so a checkpoint can carry it and a reader tell a corrupted file.
  std::uint64_t data_hash() const;

  void write(const std::string& name, std::span<const double> data, const Dims& dims) const;
  void write(const std::string& name, std::span<const std::int64_t> data, const Dims& dims) const;
  void write(const std::string& name, std::span<const std::int32_t> data, const Dims& dims) const;
  void write(const std::string& name, const std::vector<double>& data) const {
    write(name, std::span<const double>(data), Dims{data.size()});
  }

  std::vector<double> read_double(const std::string& name, Dims* dims = nullptr) const;
  std::vector<std::int64_t> read_int64(const std::string& name, Dims* dims = nullptr) const;
  Dims shape(const std::string& name) const;

  void set_attr(const std::string& name, double v) const;
  void set_attr(const std::string& name, std::int64_t v) const;
  void set_attr(const std::string& name, int v) const { set_attr(name, std::int64_t{v}); }
  void set_attr(const std::string& name, const std::string& v) const;
  void set_attr(const std::string& name, const char* v) const { set_attr(name, std::string(v)); }
  void set_attr(const std::string& name, std::span<const double> v) const;

  bool has_attr(const std::string& name) const;
  double attr_double(const std::string& name) const;
  std::int64_t attr_int64(const std::string& name) const;
  std::string attr_string(const std::string& name) const;
  std::vector<double> attr_doubles(const std::string& name) const;

  const std::string& file_path() const { return file_; }
  const std::string& path() const { return path_; }
  std::int64_t id() const { return h_.id(); }

 private:
  std::string object(const std::string& name) const;
  Handle h_;
  std::string file_;
  std::string path_;
};

class File {
 public:
  enum class Mode { create_truncate, create_exclusive, read_only, read_write };
  File(const std::string& path, Mode mode);
  Group root() const;
  // Throws WriteError when HDF5 cannot write what it still holds.
  void flush() const;
  void close();
  // Closes without checking, for error paths (the destructor does the same).
  void abandon() { h_.reset(); }
  const std::string& path() const { return path_; }

 private:
  Handle h_;
  std::string path_;
};

}  // namespace sift::h5
