// LAMMPS and LIGGGHTS text dumps (docs/interop.md has the input-script lines):
//   particles, `dump custom`:  ITEM: TIMESTEP / [ITEM: TIME] / ITEM: NUMBER OF ATOMS / ITEM: BOX
//     BOUNDS (3 lines lo hi) / ITEM: ATOMS <columns>, columns found by name: id type x|xu y|yu
//     z|zu vx vy vz radius [mass] [v_wall_fx v_wall_fy v_wall_fz: the floor wall z = 0's force
//     on the atom, as sift's LAMMPS deck writes it] [fx fy fz tqx tqy tqz: the total force and
//     torque], others ignored;
//   contacts, `dump local`:    ITEM: TIMESTEP / ITEM: NUMBER OF ENTRIES / ITEM: BOX BOUNDS /
//     ITEM: ENTRIES <columns>, columns by position:
//     LAMMPS (14): patom1 patom2 dist force fx fy fz p1 p2 p3 p4 p10 p11 p12
//       (fx fy fz the normal force on I, p1-p3 the tangential force on I, p10-p12 = x_I - x_J
//       minimum image; no contact point, so it is computed from the radii and the distance);
//     LIGGGHTS (22): pos_i(3) pos_j(3) id_i id_j periodic force(3) force_normal(3)
//       force_tangential(3) delta contactPoint(3), force = the total force on i.
// A leading `index` column of either dump is skipped.
#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>

#include "sift/cg/contact_point.hpp"
#include "sift/coupling/interop/frame_source.hpp"
#include "sift/coupling/interop/line_reader.hpp"
#include "sift/error.hpp"

namespace sift::coupling::interop {

namespace {

// Several dump files read as one stream of ITEM blocks.
class DumpStream {
 public:
  explicit DumpStream(std::vector<std::string> files) : files_(std::move(files)) {}

  // The next non-blank line, across files; false at the end of the last.
  bool next(std::string& line) {
    for (;;) {
      if (!reader_) {
        if (k_ >= files_.size()) return false;
        reader_ = std::make_unique<LineReader>(files_[k_++]);
      }
      while (reader_->next(line))
        if (line.find_first_not_of(" \t") != std::string::npos) return true;
      last_path_ = reader_->path();
      last_line_ = reader_->line();
      reader_.reset();
    }
  }
  const LineReader& at() const { return *reader_; }
  // Bytes left in this file and the later ones; unknown when one is not a regular file.
  std::optional<std::uintmax_t> remaining() {
    std::optional<std::uintmax_t> n = reader_ ? reader_->remaining() : std::uintmax_t{0};
    for (std::size_t j = k_; n && j < files_.size(); ++j) {
      std::error_code ec;
      const auto size = std::filesystem::file_size(files_[j], ec);
      n = ec ? std::nullopt : std::optional<std::uintmax_t>(*n + size);
    }
    return n;
  }
  bool open() const { return static_cast<bool>(reader_); }
  [[noreturn]] void fail(const std::string& what, const std::string& allowed = "") const {
    if (reader_) reader_->fail(what, allowed);
    throw ConfigError(last_path_.empty() ? files_.back() : last_path_, static_cast<int>(last_line_),
                      "", "", what, allowed);
  }
  // Next line that must exist (else: truncated).
  std::string must(const std::string& what) {
    std::string line;
    if (!next(line)) fail("truncated frame: file ends before " + what);
    return line;
  }

 private:
  std::vector<std::string> files_;
  std::size_t k_ = 0;
  std::unique_ptr<LineReader> reader_;
  std::string last_path_;
  long last_line_ = 0;
};

bool item(const std::string& line, const std::string& name) {
  return line.rfind("ITEM: " + name, 0) == 0;
}

// The header of one dump frame up to and including the ITEM line naming the columns.
struct DumpHeader {
  long step = 0;
  bool has_time = false;
  double time = 0.0;
  long count = 0;
  long count_line = 0;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  std::vector<std::string> columns;
  std::string file;
  long line = 0;
};

bool read_header(DumpStream& s, DumpHeader& h, const std::string& count_item,
                 const std::string& columns_item) {
  std::string line;
  if (!s.next(line)) return false;
  h = DumpHeader{};
  h.file = s.at().path();
  h.line = s.at().line();
  for (;;) {
    if (item(line, "TIMESTEP")) {
      h.step = as_integer(s.at().numbers(s.must("the time step"), 1, "time step")[0], s.at(),
                          "time step");
    } else if (item(line, "TIME")) {
      h.time = s.at().numbers(s.must("the time"), 1, "time")[0];
      h.has_time = true;
    } else if (item(line, "UNITS")) {
      s.must("the units");
    } else if (item(line, count_item)) {
      h.count =
          as_integer(s.at().numbers(s.must("the count"), 1, count_item)[0], s.at(), count_item);
      h.count_line = s.at().line();
      if (h.count < 0) s.fail(fmt::format("{} {}", count_item, h.count), ">= 0");
    } else if (item(line, "BOX BOUNDS")) {
      if (line.find("xy") != std::string::npos)
        s.fail("triclinic box", "an orthogonal box, periodic in x and y");
      for (int a = 0; a < 3; ++a) {
        const auto v = s.at().numbers(s.must("the box bounds"), 2, "box bounds line");
        h.lo[a] = v[0];
        h.hi[a] = v[1];
      }
    } else if (item(line, columns_item)) {
      const std::string names = line.substr(6 + columns_item.size());
      for (auto w : split_words(names)) h.columns.emplace_back(w);
      if (!h.columns.empty() && h.columns.front() == "index") h.columns.erase(h.columns.begin());
      return true;
    } else if (line.rfind("ITEM:", 0) == 0) {
      s.fail("unexpected '" + quote_for_message(line, 80) + "'",
             "ITEM: TIMESTEP, TIME, UNITS, " + count_item + ", BOX BOUNDS, " + columns_item);
    } else {
      s.fail("expected an ITEM: line", "a LAMMPS text dump");
    }
    line = s.must("ITEM: " + columns_item);
  }
}

// A count from a header is not trusted: each of its lines takes at least 2 bytes (a digit and
// the newline), so a count the rest of the input cannot hold is a truncated (or corrupt) frame,
// reported before reading on; the records are then grown as they are read, never allocated
// from the count.
void check_count(DumpStream& s, const DumpHeader& h, const std::string& what) {
  const auto left = s.remaining();
  if (left && static_cast<double>(h.count) * 2.0 > static_cast<double>(*left))
    throw ConfigError(h.file, static_cast<int>(h.count_line), "", "",
                      fmt::format("truncated frame: {} {} is more than the rest of the file can "
                                  "hold ({} bytes)",
                                  what, h.count, *left),
                      "a count matching the lines that follow");
}

// Frames must come in increasing time: a repeated or earlier frame (a restarted run appending to
// the same dump) would otherwise be dropped by the sampling without a word.
void check_time_order(const DumpHeader& h, double t, std::optional<Origin>& last, double& last_t,
                      long& last_step) {
  if (last && !(t > last_t))
    throw ConfigError(h.file, static_cast<int>(h.line), "", "",
                      fmt::format("frame at step {} (t = {}) is not after the frame at {}:{} "
                                  "(step {}, t = {})",
                                  h.step, t, last->file, last->line, last_step, last_t),
                      "frames in increasing time (remove repeated frames, e.g. where a restarted "
                      "run appended to the dump)");
  last = Origin{h.file, h.line};
  last_t = t;
  last_step = h.step;
}

class LammpsSource final : public FrameSource {
 public:
  LammpsSource(Format flavour, std::vector<std::string> particles,
               std::vector<std::string> contacts, const InteropConfig& io)
      : flavour_(flavour), atoms_(std::move(particles)), local_(std::move(contacts)), io_(io) {}

  bool next(RawFrame& f) override {
    DumpHeader h;
    if (!read_header(atoms_, h, "NUMBER OF ATOMS", "ATOMS")) {
      DumpHeader extra;
      if (read_header(local_, extra, "NUMBER OF ENTRIES", "ENTRIES"))
        local_.fail(
            fmt::format("contact frame at step {} after the last particle frame", extra.step));
      return false;
    }
    f = RawFrame{};
    f.particle_file = h.file;
    f.particle_header_line = h.line;
    f.lo = h.lo;
    f.hi = h.hi;
    if (h.has_time)
      f.t = h.time;
    else if (io_.time_step)
      f.t = static_cast<double>(h.step) * *io_.time_step;
    else
      atoms_.fail("the dump has no ITEM: TIME",
                  "interop.time_step = the run's timestep, or `dump_modify ID time yes`");
    check_time_order(h, f.t, last_, last_t_, last_step_);
    read_atoms(h, f);
    read_contacts(h, f);
    return true;
  }

 private:
  void read_atoms(const DumpHeader& h, RawFrame& f) {
    auto col = [&](std::initializer_list<const char*> names, bool required) -> int {
      for (const char* n : names)
        for (std::size_t k = 0; k < h.columns.size(); ++k)
          if (h.columns[k] == n) return static_cast<int>(k);
      if (required)
        throw ConfigError(h.file, static_cast<int>(atoms_.at().line()), "", "",
                          fmt::format("ITEM: ATOMS has no column {}", *names.begin()),
                          "id type x y z vx vy vz radius [mass]");
      return -1;
    };
    const int id = col({"id"}, true), type = col({"type"}, true), x = col({"x", "xu"}, true),
              y = col({"y", "yu"}, true), z = col({"z", "zu"}, true), vx = col({"vx"}, true),
              vy = col({"vy"}, true), vz = col({"vz"}, true), radius = col({"radius"}, true),
              mass = col({"mass"}, false), wfx = col({"v_wall_fx"}, false),
              wfy = col({"v_wall_fy"}, false), wfz = col({"v_wall_fz"}, false),
              fx = col({"fx"}, false), fy = col({"fy"}, false), fz = col({"fz"}, false),
              tx = col({"tqx"}, false), ty = col({"tqy"}, false), tz = col({"tqz"}, false);
    const bool wall = wfx >= 0 && wfy >= 0 && wfz >= 0;
    const bool forces = fx >= 0 && fy >= 0 && fz >= 0 && tx >= 0 && ty >= 0 && tz >= 0;
    const int ncol = static_cast<int>(h.columns.size());
    const long header = atoms_.at().line();
    check_count(atoms_, h, "NUMBER OF ATOMS");
    f.particles.reserve(static_cast<std::size_t>(std::min(h.count, 1L << 20)));
    for (long k = 0; k < h.count; ++k) {
      std::string line;
      if (!atoms_.next(line) || line.rfind("ITEM:", 0) == 0)
        atoms_.fail(fmt::format("truncated frame: {}:{} announces {} atoms, {} follow", h.file,
                                header, h.count, k));
      const auto v = atoms_.at().numbers(line, ncol, "atom line");
      RawParticle& p = f.particles.emplace_back();
      p.id = as_integer(v[id], atoms_.at(), "atom id");
      p.species = as_integer(v[type], atoms_.at(), "atom type");
      p.position = {v[x], v[y], v[z]};
      p.velocity = {v[vx], v[vy], v[vz]};
      p.radius = v[radius];
      if (mass >= 0) p.mass = v[mass];
      if (forces) {
        p.has_force = true;
        p.force = {v[fx], v[fy], v[fz]};
        p.torque = {v[tx], v[ty], v[tz]};
      }
      p.line = atoms_.at().line();
      // The floor wall's force on this atom (fix wall/gran's per-atom contacts, summed in a
      // variable): a contact with the wall z = 0 at the middle of its overlap (DESIGN §2).
      if (wall && (v[wfx] != 0.0 || v[wfy] != 0.0 || v[wfz] != 0.0)) {
        RawContact& c = f.contacts.emplace_back();
        c.id_i = p.id;
        c.id_j = RawContact::wall;
        c.force = {v[wfx], v[wfy], v[wfz]};
        c.has_point = true;
        c.point = cg::wall_contact_point(p.position, p.radius);
        c.line = p.line;
      }
    }
  }

  void read_contacts(const DumpHeader& atoms, RawFrame& f) {
    DumpHeader h;
    if (!read_header(local_, h, "NUMBER OF ENTRIES", "ENTRIES"))
      local_.fail(
          fmt::format("no contact frame for step {} of {}:{}", atoms.step, atoms.file, atoms.line),
          "a `dump local` at the same steps as the `dump custom`");
    f.contact_file = h.file;
    f.contact_header_line = h.line;
    if (h.step != atoms.step)
      throw ConfigError(h.file, static_cast<int>(h.line), "", "",
                        fmt::format("contact frame at step {}, particle frame {}:{} at step {}",
                                    h.step, atoms.file, atoms.line, atoms.step),
                        "both dumps every N steps with the same N");
    const bool liggghts = flavour_ == Format::liggghts;
    const int expected = liggghts ? 22 : 14;
    if (static_cast<int>(h.columns.size()) != expected)
      throw ConfigError(h.file, static_cast<int>(local_.at().line()), "", "",
                        fmt::format("ITEM: ENTRIES has {} columns for --from {}", h.columns.size(),
                                    format_name(flavour_)),
                        fmt::format("{} columns (docs/interop.md)", expected));
    const long header = local_.at().line();
    check_count(local_, h, "NUMBER OF ENTRIES");
    f.contacts.reserve(static_cast<std::size_t>(std::min(h.count, 1L << 20)));
    for (long k = 0; k < h.count; ++k) {
      std::string line;
      if (!local_.next(line) || line.rfind("ITEM:", 0) == 0)
        local_.fail(fmt::format("truncated frame: {}:{} announces {} entries, {} follow", h.file,
                                header, h.count, k));
      const auto v = local_.at().numbers(line, expected, "contact line");
      RawContact& c = f.contacts.emplace_back();
      c.line = local_.at().line();
      if (liggghts) {
        c.id_i = as_integer(v[6], local_.at(), "id_i");
        c.id_j = as_integer(v[7], local_.at(), "id_j");
        c.force = {v[9], v[10], v[11]};
        c.tangential = {v[15], v[16], v[17]};
        c.has_point = true;
        c.point = {v[19], v[20], v[21]};
      } else {
        c.id_i = as_integer(v[0], local_.at(), "patom1");
        c.id_j = as_integer(v[1], local_.at(), "patom2");
        c.tangential = {v[7], v[8], v[9]};
        c.force = Eigen::Vector3d(v[4], v[5], v[6]) + c.tangential;
        c.branch = {v[11], v[12], v[13]};
      }
    }
  }

  Format flavour_;
  DumpStream atoms_, local_;
  const InteropConfig& io_;
  std::optional<Origin> last_;  // the previous particle frame, for the time order
  double last_t_ = 0.0;
  long last_step_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> open_lammps(Format flavour,
                                         const std::vector<std::string>& particle_files,
                                         const std::vector<std::string>& contact_files,
                                         const InteropConfig& io) {
  if (particle_files.empty())
    throw ConfigError("sift cg", 0, "DUMPS", "", "no particle dump given",
                      "one or more dump custom files");
  if (contact_files.empty())
    throw ConfigError("sift cg", 0, "--contacts", "", "no contact dump given",
                      "one or more dump local files (docs/interop.md)");
  // Every file checked before any is read: a directory or a missing file is named as such, not
  // blamed on the other dump when its frames run out.
  for (const auto* list : {&particle_files, &contact_files})
    for (const auto& file : *list) {
      std::error_code ec;
      const auto st = std::filesystem::status(file, ec);
      if (!std::filesystem::exists(st))
        throw ConfigError(file, 0, "", "", "no such file",
                          list == &particle_files ? "a dump custom file" : "a dump local file");
      if (std::filesystem::is_directory(st))
        throw ConfigError(file, 0, "", "", "is a directory",
                          list == &particle_files ? "a dump custom file" : "a dump local file");
    }
  return std::make_unique<LammpsSource>(flavour, particle_files, contact_files, io);
}

}  // namespace sift::coupling::interop
