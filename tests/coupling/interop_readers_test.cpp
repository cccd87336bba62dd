// Readers of other codes' output (coupling/interop): frames written by the test in each format
// (interop_test_files.hpp) read back into the Frame written, and coarse-grained into the same
// fields as the same frame stored and read as sift's own HDF5 frame.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <map>

#include "cg/cg_test_frames.hpp"
#include "coupling/interop_test_files.hpp"
#include "sift/cg/fields.hpp"
#include "sift/coupling/interop/frame_source.hpp"
#include "sift/coupling/io/frames_writer.hpp"
#include "sift/error.hpp"

namespace fs = std::filesystem;
using namespace sift::coupling;
using sift::small, sift::large, sift::base;
namespace cg = sift::cg;
using namespace sift::cg;
using namespace sift::coupling::interop;
using sift::cg::testing::random_frame;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("sift_interop_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

InteropConfig mercury_config() {
  InteropConfig io;
  io.species = {{0, small}, {1, large}, {2, base}};
  return io;
}

InteropConfig lammps_config() {
  InteropConfig io;
  io.species = {{1, small}, {2, large}, {3, base}};
  return io;
}

Frame without_wall_contacts(Frame f) {
  std::erase_if(f.contacts, [](const Contact& c) { return c.j == Contact::floor_wall; });
  return f;
}

// A second frame: later, moved up and faster, with the forces reversed.
Frame later(Frame f, double t) {
  f.t = t;
  for (auto& r : f.position) r.z() += 0.25;
  for (auto& c : f.contacts) c.point.z() += 0.25;
  for (auto& v : f.velocity) v *= 1.5;
  for (auto& c : f.contacts) c.force = -c.force;
  return f;
}

std::vector<Frame> read_all(FrameSource& s, const InteropConfig& io, const Eigen::Vector3d& g) {
  std::vector<Frame> out;
  RawFrame raw;
  while (s.next(raw)) out.push_back(to_frame(raw, io, g));
  return out;
}

// Contacts keyed by unordered pair, with the force on the lower index and the contact point: the
// same set whichever orientation each contact was written and read in.
std::map<std::pair<int, int>, std::pair<Eigen::Vector3d, Eigen::Vector3d>> contact_set(
    const Frame& f) {
  std::map<std::pair<int, int>, std::pair<Eigen::Vector3d, Eigen::Vector3d>> m;
  for (const Contact& c : f.contacts) {
    const bool flip = c.j != Contact::floor_wall && c.j < c.i;
    const auto key = flip ? std::make_pair(c.j, c.i) : std::make_pair(c.i, c.j);
    REQUIRE(m.count(key) == 0);  // each contact exactly once
    m[key] = {flip ? Eigen::Vector3d(-c.force) : c.force, c.point};
  }
  return m;
}

double max_abs(const Eigen::Vector3d& v) { return v.cwiseAbs().maxCoeff(); }

// Particles bit for bit (text with 17 digits), masses from density and radius to round-off,
// contacts as a set, forces to round-off of the normal/tangential split.
void require_same_frame(const Frame& got, const Frame& want, bool points_exact) {
  REQUIRE(got.size() == want.size());
  CHECK(got.t == want.t);
  CHECK(got.area == Approx(want.area).epsilon(1e-15));
  CHECK(got.length_x == want.length_x);
  CHECK(got.length_y == want.length_y);
  for (std::size_t i = 0; i < want.size(); ++i) {
    INFO("particle " << i);
    CHECK(got.position[i] == want.position[i]);
    CHECK(got.velocity[i] == want.velocity[i]);
    CHECK(got.radius[i] == want.radius[i]);
    CHECK(got.species[i] == want.species[i]);
    CHECK(got.mass[i] == Approx(want.mass[i]).epsilon(1e-14));
  }
  const auto a = contact_set(got), b = contact_set(want);
  REQUIRE(a.size() == b.size());
  for (const auto& [key, fb] : b) {
    INFO("contact " << key.first << " " << key.second);
    REQUIRE(a.count(key) == 1);
    const auto& fa = a.at(key);
    CHECK(max_abs(fa.first - fb.first) <= 1e-14 * (1 + max_abs(fb.first)));
    if (points_exact)
      CHECK(fa.second == fb.second);
    else
      CHECK(max_abs(fa.second - fb.second) <= 1e-14 * (1 + max_abs(fb.second)));
  }
}

// The fields of two frames on one grid, every field and node, to 1e-12 of the field's largest
// value.
void require_same_fields(const Frame& got, const Frame& want) {
  CgParams p;
  p.width = 0.8;
  p.dz = 0.05;
  const cg::ProfileGrid g = cg::make_grid(p, want);
  const cg::CgFields a = cg::coarse_grain(got, p, g), b = cg::coarse_grain(want, p, g);
  std::map<std::string, std::vector<double>> fb;
  cg::for_each_field(b,
                     [&](const std::string& n, int, const std::vector<double>& d) { fb[n] = d; });
  int compared = 0;
  cg::for_each_field(a, [&](const std::string& name, int, const std::vector<double>& d) {
    const auto& e = fb.at(name);
    REQUIRE(d.size() == e.size());
    double scale = 0, diff = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
      scale = std::max(scale, std::abs(e[k]));
      diff = std::max(diff, std::abs(d[k] - e[k]));
    }
    INFO(name << ": largest difference " << diff << " of " << scale);
    CHECK(diff <= 1e-12 * scale);
    ++compared;
  });
  CHECK(compared >= 20);
}

// The frame stored as sift's own HDF5 frame and read back: the reference of the same-fields tests.
Frame via_hdf5(const Frame& f, const fs::path& dir) {
  const std::string path = (dir / "frames.h5").string();
  sift::h5::File file(path, sift::h5::File::Mode::create_truncate);
  write_frame(file.root(), 0, f, {}, true);
  return read_frame(file.root(), frame_name(0));
}

const Eigen::Vector3d g_dir(std::sin(25 * M_PI / 180), 0, -std::cos(25 * M_PI / 180));

}  // namespace

TEST_CASE("interop: MercuryDPM .data/.fstat frames read back exactly, each contact once",
          "[interop]") {
  const fs::path dir = scratch("mercury");
  const Frame f0 = random_frame(11), f1 = later(f0, 0.5);
  REQUIRE(std::count_if(f0.contacts.begin(), f0.contacts.end(),
                        [](const Contact& c) { return c.j == Contact::floor_wall; }) > 0);
  interop::testing::append_mercurydpm((dir / "chute").string(), f0);
  interop::testing::append_mercurydpm((dir / "chute").string(), f1);
  const auto src = open_mercurydpm((dir / "chute.data").string());
  const auto got = read_all(*src, mercury_config(), g_dir);
  REQUIRE(got.size() == 2);
  require_same_frame(got[0], f0, true);
  require_same_frame(got[1], f1, true);
  // the file holds both orientations of every pair; the frame each once
  CHECK(got[0].contacts.size() == f0.contacts.size());
  SECTION("the same CG fields as the frame from sift's own HDF5 frames") {
    require_same_fields(got[0], via_hdf5(f0, dir));
  }
  fs::remove_all(dir);
}

TEST_CASE("interop: the floor wall's forces from the LAMMPS particle dump (v_wall_f*)",
          "[interop]") {
  // sift's LAMMPS deck dumps fix wall/gran's per-atom force; each non-zero row is one contact
  // with the wall z = 0 at the middle of its overlap, as sift's engine lists it.
  const fs::path dir = scratch("lammps-wall");
  const Frame f0 = random_frame(14);
  REQUIRE(std::count_if(f0.contacts.begin(), f0.contacts.end(),
                        [](const Contact& c) { return c.j == Contact::floor_wall; }) > 0);
  const std::string atoms = (dir / "atoms.dump").string(), pairs = (dir / "pairs.dump").string();
  interop::testing::append_lammps_atoms(atoms, f0, 0, true, true);
  interop::testing::append_lammps_contacts(pairs, f0, 0);
  const InteropConfig io = lammps_config();
  const auto got = read_all(*open_lammps(Format::lammps, {atoms}, {pairs}, io), io, g_dir);
  REQUIRE(got.size() == 1);
  require_same_frame(got[0], f0, false);
  require_same_fields(got[0], via_hdf5(f0, dir));
  fs::remove_all(dir);
}

TEST_CASE("interop: LAMMPS dump custom + dump local read back, contact points from the radii",
          "[interop]") {
  const fs::path dir = scratch("lammps");
  const Frame f0 = without_wall_contacts(random_frame(12)), f1 = later(f0, 0.5);
  const std::string atoms = (dir / "atoms.dump").string(), pairs = (dir / "pairs.dump").string();
  SECTION("with ITEM: TIME") {
    interop::testing::append_lammps_atoms(atoms, f0, 0, true);
    interop::testing::append_lammps_atoms(atoms, f1, 500, true);
    interop::testing::append_lammps_contacts(pairs, f0, 0);
    interop::testing::append_lammps_contacts(pairs, f1, 500);
    const InteropConfig io = lammps_config();
    const auto got = read_all(*open_lammps(Format::lammps, {atoms}, {pairs}, io), io, g_dir);
    REQUIRE(got.size() == 2);
    // contact points recomputed by the DESIGN §2 rule, as random_frame built them
    require_same_frame(got[0], f0, false);
    require_same_frame(got[1], f1, false);
    require_same_fields(got[0], via_hdf5(f0, dir));
  }
  SECTION("time from the step and interop.time_step, frames split over files") {
    const std::string atoms2 = (dir / "atoms2.dump").string(),
                      pairs2 = (dir / "pairs2.dump").string();
    interop::testing::append_lammps_atoms(atoms, f0, 0, false);
    interop::testing::append_lammps_atoms(atoms2, f1, 500, false);
    interop::testing::append_lammps_contacts(pairs, f0, 0);
    interop::testing::append_lammps_contacts(pairs2, f1, 500);
    InteropConfig io = lammps_config();
    io.time_step = 1e-3;
    const auto got =
        read_all(*open_lammps(Format::lammps, {atoms, atoms2}, {pairs, pairs2}, io), io, g_dir);
    REQUIRE(got.size() == 2);
    CHECK(got[1].t == 0.5);
    require_same_frame(got[0], f0, false);
  }
  fs::remove_all(dir);
}

TEST_CASE("interop: LIGGGHTS pair/gran/local in one or both orientations gives each contact once",
          "[interop]") {
  const fs::path dir = scratch("liggghts");
  const Frame f0 = without_wall_contacts(random_frame(13));
  const std::string atoms = (dir / "atoms.dump").string(), pairs = (dir / "pairs.dump").string();
  const bool both = GENERATE(false, true);
  interop::testing::append_lammps_atoms(atoms, f0, 0, true);
  interop::testing::append_liggghts_contacts(pairs, f0, 0, both);
  const InteropConfig io = lammps_config();
  const auto got = read_all(*open_lammps(Format::liggghts, {atoms}, {pairs}, io), io, g_dir);
  REQUIRE(got.size() == 1);
  require_same_frame(got[0], f0, true);
  require_same_fields(got[0], via_hdf5(f0, dir));
  fs::remove_all(dir);
}

TEST_CASE("interop: SI files become sift's scaled units", "[interop]") {
  const fs::path dir = scratch("units");
  // The frame in SI: d_s = 2 mm, g = 9.81 m/s^2, density 2500 kg/m^3.
  const double d_s = 0.002, g = 9.81, rho = 2500;
  const double L = d_s, T = std::sqrt(d_s / g), M = rho * M_PI * d_s * d_s * d_s / 6;
  const Frame f = random_frame(14);
  Frame si = f;
  si.t *= T;
  si.length_x *= L;
  si.length_y *= L;
  for (auto& r : si.position) r *= L;
  for (auto& v : si.velocity) v *= L / T;
  for (auto& a : si.radius) a *= L;
  for (auto& c : si.contacts) {
    c.point *= L;
    c.force *= M * L / (T * T);
  }
  interop::testing::append_mercurydpm((dir / "si").string(), si);
  InteropConfig io = mercury_config();
  io.d_s = d_s;
  io.gravity = g;
  io.density[-1] = rho;
  const auto got = read_all(*open_mercurydpm((dir / "si").string()), io, g_dir);
  REQUIRE(got.size() == 1);
  const Frame& h = got[0];
  for (std::size_t i = 0; i < f.size(); ++i) {
    CHECK(max_abs(h.position[i] - f.position[i]) <= 1e-13 * (1 + max_abs(f.position[i])));
    CHECK(max_abs(h.velocity[i] - f.velocity[i]) <= 1e-13 * (1 + max_abs(f.velocity[i])));
    CHECK(h.radius[i] == Approx(f.radius[i]).epsilon(1e-14));
    CHECK(h.mass[i] == Approx(f.mass[i]).epsilon(1e-13));  // small: 1, large: 3.375
  }
  CHECK(h.area == Approx(f.area).epsilon(1e-14));
  fs::remove_all(dir);
}

TEST_CASE("interop: the fixed-particle rule makes particles below a height base particles",
          "[interop]") {
  const fs::path dir = scratch("fixed");
  const Frame f = random_frame(15);
  interop::testing::append_mercurydpm((dir / "run").string(), f);
  // File species 2 (the base) declared "small": only the height rule can make them base.
  InteropConfig io = mercury_config();
  io.species[2] = small;
  io.fixed_below = 0.2;  // random_frame: base z in [-0.1, 0.1], flowing from 0.3
  const auto got = read_all(*open_mercurydpm((dir / "run").string()), io, g_dir);
  REQUIRE(got.size() == 1);
  CHECK(got[0].species == f.species);
  fs::remove_all(dir);
}

TEST_CASE("interop: unknown species and truncated frames name the file and line", "[interop]") {
  const fs::path dir = scratch("bad");
  const Frame f = random_frame(16, 20, 4);
  interop::testing::append_mercurydpm((dir / "run").string(), f);
  InteropConfig io = mercury_config();
  io.species.erase(2);  // base particles (the first 4 lines after the header) unknown
  auto src = open_mercurydpm((dir / "run").string());
  RawFrame raw;
  REQUIRE(src->next(raw));
  try {
    to_frame(raw, io, g_dir);
    FAIL("no error");
  } catch (const sift::ConfigError& e) {
    CHECK(std::string(e.what()).find((dir / "run.data").string() + ":2: unknown species 2") !=
          std::string::npos);
  }
}

TEST_CASE("interop: particle ids past 32 bits keep every contact", "[interop]") {
  // LAMMPS ids are 64-bit: ids 5 and 5 + 2^32 once made one "pair" with particle 1, and the
  // second contact was dropped as the first one's other orientation.
  RawFrame raw;
  raw.lo = Eigen::Vector3d(0, 0, 0);
  raw.hi = Eigen::Vector3d(10, 10, 10);
  const long far = 5 + (1L << 32);
  const Eigen::Vector3d at[3] = {{5, 5, 5}, {5.9, 5, 5}, {5, 5.9, 5}};
  const long ids[3] = {1, 5, far};
  for (int k = 0; k < 3; ++k) {
    RawParticle p;
    p.id = ids[k];
    p.species = 1;
    p.position = at[k];
    p.radius = 0.5;
    p.line = k + 1;
    raw.particles.push_back(p);
  }
  for (long j : {5L, far}) {
    RawContact c;
    c.id_i = 1;
    c.id_j = j;
    c.force = Eigen::Vector3d(1, 0, 0);
    c.branch = at[0] - at[j == 5 ? 1 : 2];
    c.line = static_cast<long>(raw.contacts.size()) + 1;
    raw.contacts.push_back(c);
  }
  const Frame f = to_frame(raw, lammps_config(), g_dir);
  REQUIRE(f.contacts.size() == 2);
  CHECK(f.contacts[0].j != f.contacts[1].j);
}

TEST_CASE("interop: the small diameter is the unit, and small and large are not swapped",
          "[interop]") {
  const fs::path dir = scratch("interop_sizes");
  const Frame f0 = without_wall_contacts(random_frame(14));  // diameters 1 and 1.5 (scaled)
  const std::string atoms = (dir / "atoms.dump").string(), pairs = (dir / "pairs.dump").string();
  interop::testing::append_lammps_atoms(atoms, f0, 0, true);
  interop::testing::append_lammps_contacts(pairs, f0, 0);
  auto read = [&](const InteropConfig& io) {
    return read_all(*open_lammps(Format::lammps, {atoms}, {pairs}, io), io, g_dir);
  };
  REQUIRE(read(lammps_config()).size() == 1);
  // An SI d_s on a dump in LJ units: particles of 500 d_s (coarse-grained silently before).
  InteropConfig si = lammps_config();
  si.d_s = 0.002;
  REQUIRE_THROWS_WITH(read(si), Catch::Contains("mean diameter of 500 d_s"));
  // Small and large swapped in the map: B changed sign, silently.
  InteropConfig swapped = lammps_config();
  swapped.species = {{1, large}, {2, small}, {3, base}};
  REQUIRE_THROWS_WITH(read(swapped), Catch::Contains("are smaller than those mapped to \"small\""));
  fs::remove_all(dir);
}
