#include "sift/h5/h5.hpp"

#include <hdf5.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fmt/core.h>

#include <type_traits>

#include "sift/error.hpp"
#include "sift/fnv1a.hpp"

namespace sift::h5 {

WriteError::WriteError(std::string path, std::string object, std::string problem)
    : std::runtime_error(object.empty() ? fmt::format("{}: {}", path, problem)
                                        : fmt::format("{}: {}: {}", path, object, problem)),
      path_(std::move(path)),
      object_(std::move(object)) {}

namespace {

// HDF5 prints its own error stack to stderr by default; sift reports errors itself. It also
// closes every file still open when the process exits; after a close that failed (a full disk)
// HDF5 1.10 keeps the half-freed file's id and that second close crashes, so sift, whose files
// are all closed by their owners, turns that off (H5dont_atexit must precede any other call).
struct SilenceHdf5 {
  SilenceHdf5() {
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
};
const SilenceHdf5 silence_hdf5;

// HDF5's reason for the failure just reported, from its error stack: the system error of the
// lowest level where there is one ("File too large (errno 27)"), else the innermost message.
std::string hdf5_reason() {
  std::vector<std::string> descs;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
        if (e && e->desc) static_cast<std::vector<std::string>*>(data)->emplace_back(e->desc);
        return 0;
      },
      &descs);
  H5Eclear2(H5E_DEFAULT);
  for (auto it = descs.rbegin(); it != descs.rend(); ++it) {
    const auto en = it->find("errno = ");
    if (en == std::string::npos) continue;
    const auto msg = it->find("error message = '", en);
    const std::string number = it->substr(en + 8, it->find_first_not_of("0123456789", en + 8) - en - 8);
    if (msg == std::string::npos) return "errno " + number;
    const auto start = msg + 17, end = it->find('\'', start);
    return fmt::format("{} (errno {})", it->substr(start, end - start), number);
  }
  return descs.empty() ? std::string() : descs.back();
}

[[noreturn]] void write_failed(const std::string& file, const std::string& object,
                               const std::string& what) {
  const std::string reason = hdf5_reason();
  throw WriteError(file, object, reason.empty() ? what : what + ": " + reason);
}

// A negative HDF5 status (herr_t, htri_t or hid_t) in a write is a WriteError.
template <class R>
R checked(R status, const std::string& file, const std::string& object, const char* what) {
  if (status < 0) write_failed(file, object, what);
  return status;
}

int close_file(std::int64_t id) { return H5Fclose(id); }
int close_group(std::int64_t id) { return H5Gclose(id); }
int close_dataset(std::int64_t id) { return H5Dclose(id); }
int close_space(std::int64_t id) { return H5Sclose(id); }
int close_attr(std::int64_t id) { return H5Aclose(id); }
int close_type(std::int64_t id) { return H5Tclose(id); }
int close_plist(std::int64_t id) { return H5Pclose(id); }

template <class T>
hid_t native_type() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
  if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
}

std::vector<hsize_t> to_hsize(const Dims& dims) { return {dims.begin(), dims.end()}; }

std::uint64_t element_count(const Dims& dims) {
  std::uint64_t n = 1;
  for (auto d : dims) n *= d;
  return n;
}

Handle simple_space(const Dims& dims, const std::string& file, const std::string& object) {
  if (dims.empty())
    return Handle(checked(H5Screate(H5S_SCALAR), file, object, "cannot create dataspace"),
                  close_space);
  auto h = to_hsize(dims);
  return Handle(checked(H5Screate_simple(static_cast<int>(h.size()), h.data(), nullptr), file,
                        object, "cannot create dataspace"),
                close_space);
}

// A link-creation property list that creates missing intermediate groups.
Handle intermediate_lcpl(const std::string& file, const std::string& object) {
  Handle lcpl(checked(H5Pcreate(H5P_LINK_CREATE), file, object, "cannot create property list"),
              close_plist);
  checked(H5Pset_create_intermediate_group(lcpl.id(), 1), file, object,
          "cannot set property list");
  return lcpl;
}

template <class T>
void write_dataset(const Group& g, const std::string& name, std::span<const T> data,
                   const Dims& dims, const std::string& object) {
  if (element_count(dims) != data.size())
    throw IoError(g.file_path(), object, "shape does not match the number of values");
  const std::string& file = g.file_path();
  if (g.exists(name))
    checked(H5Ldelete(g.id(), name.c_str(), H5P_DEFAULT), file, object,
            "cannot replace the existing dataset");
  Handle space = simple_space(dims, file, object);
  Handle lcpl = intermediate_lcpl(file, object);
  Handle dset(checked(H5Dcreate2(g.id(), name.c_str(), native_type<T>(), space.id(), lcpl.id(),
                                 H5P_DEFAULT, H5P_DEFAULT),
                      file, object, "cannot create dataset"),
              close_dataset);
  if (!data.empty())
    checked(H5Dwrite(dset.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
            file, object, "cannot write dataset");
  checked(dset.close(), file, object, "cannot close dataset");
}

template <class T>
std::vector<T> read_dataset(const Group& g, const std::string& name, Dims* dims,
                            const std::string& object) {
  Handle dset(H5Dopen2(g.id(), name.c_str(), H5P_DEFAULT), close_dataset);
  if (!dset.valid()) throw IoError(g.file_path(), object, "no such dataset");
  Handle space(H5Dget_space(dset.id()), close_space);
  const int rank = H5Sget_simple_extent_ndims(space.id());
  std::vector<hsize_t> h(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space.id(), h.data(), nullptr);
  Dims d(h.begin(), h.end());
  // HDF5 converts on read: floats into an integer dataset's reader are truncated without a word
  // (contact index 320.5 read as 320). Integers are exact as doubles.
  {
    Handle type(H5Dget_type(dset.id()), close_type);
    const H5T_class_t cls = type.valid() ? H5Tget_class(type.id()) : H5T_NO_CLASS;
    const bool ok = std::is_integral_v<T> ? cls == H5T_INTEGER
                                          : cls == H5T_FLOAT || cls == H5T_INTEGER;
    if (!ok)
      throw IoError(g.file_path(), object,
                    std::is_integral_v<T> ? "not an integer dataset (indices, species and counts "
                                            "are stored as integers)"
                                          : "not a numeric dataset");
  }
  std::vector<T> out(element_count(d));
  if (!out.empty() &&
      H5Dread(dset.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw IoError(g.file_path(), object, "cannot read dataset");
  if (dims) *dims = std::move(d);
  return out;
}

Handle create_attr(const Group& g, const std::string& name, hid_t type, const Dims& dims,
                   const std::string& object) {
  const std::string& file = g.file_path();
  if (checked(H5Aexists(g.id(), name.c_str()), file, object, "cannot look up attribute") > 0)
    checked(H5Adelete(g.id(), name.c_str()), file, object, "cannot replace attribute");
  Handle space = simple_space(dims, file, object);
  return Handle(checked(H5Acreate2(g.id(), name.c_str(), type, space.id(), H5P_DEFAULT,
                                   H5P_DEFAULT),
                        file, object, "cannot create attribute"),
                close_attr);
}

// Creates attribute `name` of `type` and shape `dims`, writes `data` and closes it, every step
// checked.
void write_attr(const Group& g, const std::string& name, hid_t type, const Dims& dims,
                const void* data, const std::string& object) {
  Handle a = create_attr(g, name, type, dims, object);
  checked(H5Awrite(a.id(), type, data), g.file_path(), object, "cannot write attribute");
  checked(a.close(), g.file_path(), object, "cannot close attribute");
}

Handle open_attr(const Group& g, const std::string& name, const std::string& object) {
  Handle a(H5Aopen(g.id(), name.c_str(), H5P_DEFAULT), close_attr);
  if (!a.valid()) throw IoError(g.file_path(), object, "no such attribute");
  return a;
}

template <class T>
T read_scalar_attr(const Group& g, const std::string& name, const std::string& object) {
  Handle a = open_attr(g, name, object);
  T v{};
  if (H5Aread(a.id(), native_type<T>(), &v) < 0)
    throw IoError(g.file_path(), object, "cannot read attribute");
  return v;
}

}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

void Handle::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = -1;
}

int Handle::close() {
  const int r = id_ >= 0 && close_ ? close_(id_) : 0;
  id_ = -1;
  return r;
}

std::string Group::object(const std::string& name) const {
  if (path_.empty() || path_ == "/") return "/" + name;
  return path_ + "/" + name;
}

Group Group::require_group(const std::string& name) const {
  if (exists(name)) return open_group(name);
  Handle lcpl = intermediate_lcpl(file_, object(name));
  Handle g(checked(H5Gcreate2(h_.id(), name.c_str(), lcpl.id(), H5P_DEFAULT, H5P_DEFAULT), file_,
                   object(name), "cannot create group"),
           close_group);
  return Group(std::move(g), file_, object(name));
}

Group Group::open_group(const std::string& name) const {
  Handle g(H5Gopen2(h_.id(), name.c_str(), H5P_DEFAULT), close_group);
  if (!g.valid()) throw IoError(file_, object(name), "no such group");
  return Group(std::move(g), file_, object(name));
}

bool Group::exists(const std::string& name) const {
  // H5Lexists needs each intermediate link to exist, so walk the path.
  std::string partial;
  std::size_t start = 0;
  while (start <= name.size()) {
    const auto slash = name.find('/', start);
    partial = name.substr(0, slash == std::string::npos ? name.size() : slash);
    if (H5Lexists(h_.id(), partial.c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return true;
}

std::uint64_t Group::data_hash() const {
  Fnv1a h;
  auto mix = [&h](const void* p, std::size_t n) { h.add(p, n); };
  for (const std::string& name : children()) {
    Handle obj(H5Oopen(h_.id(), name.c_str(), H5P_DEFAULT), H5Oclose);
    if (!obj.valid()) throw IoError(file_, object(name), "cannot open");
    mix(name.data(), name.size() + 1);
    const H5I_type_t kind = H5Iget_type(obj.id());
    if (kind == H5I_GROUP) {
      const std::uint64_t sub = open_group(name).data_hash();
      mix(&sub, sizeof sub);
    } else if (kind == H5I_DATASET) {
      Handle type(H5Dget_type(obj.id()), close_type);
      if (H5Tget_class(type.id()) == H5T_INTEGER) {
        const auto v = read_int64(name);
        mix(v.data(), v.size() * sizeof(std::int64_t));
      } else if (H5Tget_class(type.id()) == H5T_FLOAT) {
        const auto v = read_double(name);
        mix(v.data(), v.size() * sizeof(double));
      }
    }
  }
  return h.value();
}

std::vector<std::string> Group::children() const {
  std::vector<std::string> names;
  H5Literate(
      h_.id(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->emplace_back(name);
        return 0;
      },
      &names);
  return names;
}

void Group::write(const std::string& name, std::span<const double> data, const Dims& dims) const {
  write_dataset<double>(*this, name, data, dims, object(name));
}
void Group::write(const std::string& name, std::span<const std::int64_t> data,
                  const Dims& dims) const {
  write_dataset<std::int64_t>(*this, name, data, dims, object(name));
}
void Group::write(const std::string& name, std::span<const std::int32_t> data,
                  const Dims& dims) const {
  write_dataset<std::int32_t>(*this, name, data, dims, object(name));
}

std::vector<double> Group::read_double(const std::string& name, Dims* dims) const {
  return read_dataset<double>(*this, name, dims, object(name));
}
std::vector<std::int64_t> Group::read_int64(const std::string& name, Dims* dims) const {
  return read_dataset<std::int64_t>(*this, name, dims, object(name));
}

Dims Group::shape(const std::string& name) const {
  Handle dset(H5Dopen2(h_.id(), name.c_str(), H5P_DEFAULT), close_dataset);
  if (!dset.valid()) throw IoError(file_, object(name), "no such dataset");
  Handle space(H5Dget_space(dset.id()), close_space);
  const int rank = H5Sget_simple_extent_ndims(space.id());
  std::vector<hsize_t> h(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space.id(), h.data(), nullptr);
  return Dims(h.begin(), h.end());
}

void Group::set_attr(const std::string& name, double v) const {
  write_attr(*this, name, H5T_NATIVE_DOUBLE, {}, &v, object(name));
}
void Group::set_attr(const std::string& name, std::int64_t v) const {
  write_attr(*this, name, H5T_NATIVE_INT64, {}, &v, object(name));
}
void Group::set_attr(const std::string& name, std::span<const double> v) const {
  write_attr(*this, name, H5T_NATIVE_DOUBLE, Dims{v.size()}, v.data(), object(name));
}
void Group::set_attr(const std::string& name, const std::string& v) const {
  // Variable-length UTF-8 strings: what h5py and other tools read as str.
  const std::string obj = object(name);
  Handle type(checked(H5Tcopy(H5T_C_S1), file_, obj, "cannot create string type"), close_type);
  checked(H5Tset_size(type.id(), H5T_VARIABLE), file_, obj, "cannot create string type");
  checked(H5Tset_cset(type.id(), H5T_CSET_UTF8), file_, obj, "cannot create string type");
  const char* p = v.c_str();
  write_attr(*this, name, type.id(), {}, &p, obj);
}

bool Group::has_attr(const std::string& name) const {
  return H5Aexists(h_.id(), name.c_str()) > 0;
}
double Group::attr_double(const std::string& name) const {
  return read_scalar_attr<double>(*this, name, object(name));
}
std::int64_t Group::attr_int64(const std::string& name) const {
  return read_scalar_attr<std::int64_t>(*this, name, object(name));
}
std::vector<double> Group::attr_doubles(const std::string& name) const {
  Handle a = open_attr(*this, name, object(name));
  Handle space(H5Aget_space(a.id()), close_space);
  std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.id())));
  if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, v.data()) < 0)
    throw IoError(file_, object(name), "cannot read attribute");
  return v;
}
std::string Group::attr_string(const std::string& name) const {
  Handle a = open_attr(*this, name, object(name));
  Handle ftype(H5Aget_type(a.id()), close_type);
  if (H5Tget_class(ftype.id()) != H5T_STRING)
    throw IoError(file_, object(name), "attribute is not a string");
  if (H5Tis_variable_str(ftype.id()) > 0) {
    Handle mtype(H5Tcopy(H5T_C_S1), close_type);
    H5Tset_size(mtype.id(), H5T_VARIABLE);
    H5Tset_cset(mtype.id(), H5Tget_cset(ftype.id()));
    char* p = nullptr;
    if (H5Aread(a.id(), mtype.id(), &p) < 0) throw IoError(file_, object(name), "cannot read");
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  const std::size_t n = H5Tget_size(ftype.id());
  std::string s(n, '\0');
  H5Aread(a.id(), ftype.id(), s.data());
  if (auto z = s.find('\0'); z != std::string::npos) s.resize(z);
  return s;
}

File::File(const std::string& path, Mode mode) : path_(path) {
  if (mode != Mode::read_only) {
    // A write past a file-size limit (ulimit -f) then fails with EFBIG, reported as a
    // WriteError, instead of killing the process with SIGXFSZ.
    static const bool xfsz_ignored = [] { return std::signal(SIGXFSZ, SIG_IGN) != SIG_ERR; }();
    (void)xfsz_ignored;
  }
  // Closing the file closes every object still open in it, so close() really releases the file
  // (and its lock) even while Group handles are alive; those then refer to nothing.
  Handle fapl(checked(H5Pcreate(H5P_FILE_ACCESS), path, "", "cannot create property list"),
              close_plist);
  checked(H5Pset_fclose_degree(fapl.id(), H5F_CLOSE_STRONG), path, "", "cannot set property list");
  hid_t id = -1;
  errno = 0;
  switch (mode) {
    case Mode::create_truncate: id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id()); break;
    case Mode::create_exclusive: id = H5Fcreate(path.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl.id()); break;
    case Mode::read_only: id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.id()); break;
    case Mode::read_write: id = H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.id()); break;
  }
  if (id < 0) {
    const int os_error = errno;  // the failed open()'s, before anything else can set it
    const bool creating = mode == Mode::create_truncate || mode == Mode::create_exclusive;
    const std::string reason = hdf5_reason();
    std::string what = creating ? "cannot create HDF5 file" : "cannot open as an HDF5 file";
    if (!reason.empty()) what += " (" + reason + ")";
    // A full disk or quota, or the device failing, is a failed write (exit 3), not bad input: a
    // checkpoint's temporary file can meet it in the middle of a run.
    if (creating && (os_error == ENOSPC || os_error == EDQUOT || os_error == EIO))
      throw WriteError(path, "", what + ": " + std::strerror(os_error));
    throw IoError(path, "", what);
  }
  h_ = Handle(id, close_file);
}

Group File::root() const {
  Handle g(H5Gopen2(h_.id(), "/", H5P_DEFAULT), close_group);
  if (!g.valid()) throw IoError(path_, "/", "cannot open the root group");
  return Group(std::move(g), path_, "/");
}

void File::flush() const {
  checked(H5Fflush(h_.id(), H5F_SCOPE_GLOBAL), path_, "", "cannot flush (write to disk)");
}

void File::close() {
  if (!h_.valid()) return;
  checked(h_.close(), path_, "", "cannot close (write what was still held to disk)");
}

}  // namespace sift::h5
