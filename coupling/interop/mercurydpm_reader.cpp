// MercuryDPM output (3D, "format 14"), as MercuryDPM's own writers lay it out:
//   NAME.data, per frame:  N t xmin ymin zmin xmax ymax zmax
//                          N lines  x y z vx vy vz r a1 a2 a3 wx wy wz s
//   NAME.fstat, per frame: # t 1
//                          # xmin ymin zmin xmax ymax zmax
//                          # rmin rmax 0 0 0 0
//                          per contact  t i j cx cy cz delta delta_t fn ft nx ny nz tx ty tz
// with the force on i = fn n + ft t (n the unit normal from j to i), j < 0 a wall
// (-(wall index + 1)), particle pairs usually in both orientations. Particles keep their order
// in every frame and the fstat's i, j are positions in the .data frame.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "sift/coupling/interop/frame_source.hpp"
#include "sift/coupling/interop/line_reader.hpp"
#include "sift/error.hpp"

namespace sift::coupling::interop {

namespace {

bool blank(const std::string& s) { return s.find_first_not_of(" \t") == std::string::npos; }

bool starts_with_hash(const std::string& s) {
  const auto k = s.find_first_not_of(" \t");
  return k != std::string::npos && s[k] == '#';
}

class MercuryDpmSource final : public FrameSource {
 public:
  MercuryDpmSource(const std::string& data, const std::string& fstat)
      : data_(data), fstat_(fstat) {}

  bool next(RawFrame& f) override {
    std::string line;
    do {
      if (!data_.next(line)) {
        // The .data ended; a further fstat frame has no particles.
        std::string rest;
        while (fstat_.next(rest))
          if (!blank(rest))
            fstat_.fail("contact frame without a particle frame in " + data_.path());
        return false;
      }
    } while (blank(line));
    f = RawFrame{};
    f.particle_file = data_.path();
    f.contact_file = fstat_.path();
    f.particle_header_line = data_.line();
    const auto words = split_words(line);
    if (words.size() == 6)
      data_.fail("2D .data header (N t xmin ymin xmax ymax)",
                 "3D runs: N t xmin ymin zmin xmax ymax zmax");
    const auto h = data_.numbers(line, 8, "frame header (N t xmin ymin zmin xmax ymax zmax)");
    const long n = as_integer(h[0], data_, "particle count");
    if (n < 0) data_.fail(fmt::format("particle count {}", n), ">= 0");
    f.t = h[1];
    f.lo = {h[2], h[3], h[4]};
    f.hi = {h[5], h[6], h[7]};
    const long header = data_.line();
    // Frames in increasing time: a repeated or earlier one would be dropped by the sampling.
    if (last_line_ > 0 && !(f.t > last_t_))
      data_.fail(fmt::format("frame at t = {} is not after the frame at {}:{} (t = {})", f.t,
                             data_.path(), last_line_, last_t_),
                 "frames in increasing time (remove repeated frames, e.g. of a restarted run)");
    last_t_ = f.t;
    last_line_ = header;
    // The count is not trusted: each particle line takes at least 2 bytes, and the particles are
    // grown as they are read, never allocated from the count.
    if (const auto left = data_.remaining();
        left && static_cast<double>(n) * 2.0 > static_cast<double>(*left))
      data_.fail(fmt::format("truncated frame: particle count {} is more than the rest of the "
                             "file can hold ({} bytes)",
                             n, *left),
                 "a count matching the particle lines that follow");
    f.particles.reserve(static_cast<std::size_t>(std::min(n, 1L << 20)));
    for (long k = 0; k < n; ++k) {
      if (!data_.next(line))
        data_.fail(
            fmt::format("truncated frame: the header at line {} announces {} particles, the "
                        "file ends after {}",
                        header, n, k));
      const auto v =
          data_.numbers(line, 14, "particle line (x y z vx vy vz r a1 a2 a3 wx wy wz s)");
      RawParticle& p = f.particles.emplace_back();
      p.id = k;
      p.position = {v[0], v[1], v[2]};
      p.velocity = {v[3], v[4], v[5]};
      p.radius = v[6];
      p.species = as_integer(v[13], data_, "species index");
      p.line = data_.line();
    }
    read_contacts(f);
    return true;
  }

 private:
  void read_contacts(RawFrame& f) {
    std::string line;
    do {
      if (!fstat_.next(line))
        fstat_.fail(fmt::format("file ends before the frame at t = {} of {}:{}", f.t, data_.path(),
                                f.particle_header_line));
    } while (blank(line));
    if (!starts_with_hash(line))
      fstat_.fail("expected a frame header '# t ...'", "# t 1, # box, # rmin rmax 0 0 0 0");
    f.contact_header_line = fstat_.line();
    const auto h = fstat_.numbers(line.substr(line.find('#') + 1), -1, "frame header");
    if (h.empty()) fstat_.fail("frame header without a time", "# t 1");
    // The two files may print times with different precision (6 digits at worst).
    if (std::abs(h[0] - f.t) > 1e-5 * std::max(1.0, std::abs(f.t)))
      fstat_.fail(
          fmt::format("contact frame at t = {}, but the particle frame at {}:{} is at t = {}", h[0],
                      data_.path(), f.particle_header_line, f.t),
          "the frames of NAME.data and NAME.fstat in the same order");
    for (int k = 0; k < 2; ++k)
      if (!fstat_.next(line) || !starts_with_hash(line))
        fstat_.fail("truncated frame header: three '#' lines expected");
    while (fstat_.next(line)) {
      if (blank(line)) continue;
      if (starts_with_hash(line)) {
        fstat_.unread();
        break;
      }
      const auto v = fstat_.numbers(
          line, 16, "contact line (t i j cx cy cz delta delta_t fn ft nx ny nz tx ty tz)");
      RawContact c;
      c.id_i = as_integer(v[1], fstat_, "particle index i");
      const long j = as_integer(v[2], fstat_, "particle index j");
      c.id_j = j < 0 ? RawContact::wall : j;
      c.has_point = true;
      c.point = {v[3], v[4], v[5]};
      const Eigen::Vector3d n(v[10], v[11], v[12]), t(v[13], v[14], v[15]);
      // The force is fn n + ft t with unit directions: a normal of length 100 scaled the
      // contact stress 100-fold without a word. (The file's few printed digits: 1e-3.)
      constexpr double unit_tolerance = 1e-3;
      if (!(std::abs(n.norm() - 1.0) <= unit_tolerance))
        fstat_.fail(fmt::format("normal ({}, {}, {}) of length {:.6g}", n.x(), n.y(), n.z(),
                                n.norm()),
                    "a unit normal nx ny nz");
      if (v[9] != 0.0 && !(std::abs(t.norm() - 1.0) <= unit_tolerance))
        fstat_.fail(fmt::format("tangent ({}, {}, {}) of length {:.6g} with ft = {}", t.x(), t.y(),
                                t.z(), t.norm(), v[9]),
                    "a unit tangent tx ty tz where ft is not 0");
      c.force = v[8] * n + v[9] * t;
      c.line = fstat_.line();
      f.contacts.push_back(c);
    }
  }

  LineReader data_, fstat_;
  double last_t_ = 0.0;
  long last_line_ = 0;  // header line of the previous frame (0: none yet)
};

std::string strip(const std::string& name, const std::string& ext) {
  return name.size() > ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0
             ? name.substr(0, name.size() - ext.size())
             : name;
}

}  // namespace

std::unique_ptr<FrameSource> open_mercurydpm(const std::string& name) {
  const std::string stem = strip(strip(name, ".data"), ".fstat");
  std::error_code ec;
  if (std::filesystem::is_directory(name, ec))
    throw ConfigError(name, 0, "--from mercurydpm", "", "is a directory",
                      "NAME of NAME.data and NAME.fstat");
  return std::make_unique<MercuryDpmSource>(stem + ".data", stem + ".fstat");
}

}  // namespace sift::coupling::interop
