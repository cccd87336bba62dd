// Stored-reference regression, in the manner of LAMMPS's force-style YAML references: one
// configuration of a flowing chute (positions, velocities, spins of every particle) kept in
// tests/coupling/reference/chute_frame.txt with the forces and torques sift's engine gives it after
// 20 steps and the coarse-grained fields of that frame. Twenty steps are short enough that
// round-off does not grow into chaos, so any change of the contact law, the integrator, the
// neighbour list or the coarse-graining that moves a number by more than the tolerance fails here,
// while changes that only reorder sums pass. The other tests check the physics against
// independent truths; this one says when the numbers moved at all.
//
// To rewrite the reference after a deliberate change of the arithmetic (say which in the commit):
//   SIFT_WRITE_REFERENCE=1 build/tests/test_coupling "[reference]"
// That runs the chute again for a new configuration; SIFT_WRITE_REFERENCE=cg keeps the stored
// configuration, forces and spins and rewrites only the coarse-grained fields (after a change of
// the coarse-graining alone, whose diff should then show nothing else).
#include <catch2/catch.hpp>

#include <fmt/core.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sift/cg/fields.hpp"
#include "sift/coupling/pipeline/engine_frame.hpp"
#include "sift/dem/engine.hpp"

namespace {

namespace cg = sift::cg;
namespace dem = sift::dem;

const std::filesystem::path reference_file =
    std::filesystem::path(SIFT_SOURCE_DIR) / "tests" / "coupling" / "reference" / "chute_frame.txt";

constexpr int steps = 20;
constexpr double tolerance = 1e-9;  // of each quantity's largest magnitude

dem::DemParams params() {
  dem::DemParams p;
  p.n_small = 150;
  p.n_large = 44;
  p.length = 8.0;
  p.width = 5.0;
  p.angle_deg = 25.0;
  p.contact_time = 0.05;
  p.time_step = p.contact_time / 50.0;
  p.seed = 3;
  p.threads = 1;
  return p;
}

cg::CgParams cg_params() {
  cg::CgParams c;
  c.width = 1.0;
  c.dz = 0.5;
  return c;
}

// A flowing configuration: the chute poured and run for 10 time units. Only the writer makes it;
// the test reads it back, so the reference does not depend on a long, chaotic trajectory.
dem::Scene flowing_configuration() {
  dem::Engine e(params());
  e.advance(10000);
  dem::Scene s;
  s.length = e.length();
  s.width = e.width();
  s.gravity = e.gravity();
  s.floor_wall = true;
  s.position = e.positions();
  s.velocity = e.velocities();
  s.omega = e.angular_velocities();
  s.species = e.species();
  return s;
}

// Named columns of numbers: "forces" (n x 6), and one per coarse-grained field (nz x components).
using Table = std::map<std::string, std::vector<double>>;

Table evaluate(const dem::Scene& s) {
  dem::Engine e(params(), s);
  e.advance(steps);
  Table t;
  auto& f = t["forces"];
  auto& spin = t["spins"];  // torques are not exposed per id; the spins they changed are
  const auto force = e.forces();
  const auto w = e.angular_velocities();
  for (std::size_t i = 0; i < force.size(); ++i) {
    f.insert(f.end(), {force[i].x(), force[i].y(), force[i].z()});
    spin.insert(spin.end(), {w[i].x(), w[i].y(), w[i].z()});
  }
  const cg::Frame frame = sift::coupling::engine_frame(e, true);
  const cg::CgParams cp = cg_params();
  const cg::CgFields fields = cg::coarse_grain(frame, cp, cg::make_grid(cp, frame));
  t["z"] = fields.z;
  cg::for_each_field(fields, [&](const std::string& name, int, const std::vector<double>& v) {
    t["cg." + name] = v;
  });
  return t;
}

void write(const dem::Scene& s, const Table& t) {
  std::filesystem::create_directories(reference_file.parent_path());
  std::ofstream out(reference_file);
  out << "# sift stored reference (tests/coupling/stored_reference_test.cpp): a flowing chute "
         "configuration,\n# then the forces and spins after "
      << steps << " steps and the coarse-grained fields.\n";
  out << "box " << fmt::format("{:.17g} {:.17g} {:.17g} {:.17g} {:.17g}", s.length, s.width,
                               s.gravity.x(), s.gravity.y(), s.gravity.z())
      << "\n";
  out << "particles " << s.position.size() << "\n";
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    out << s.species[i];
    for (const auto* v : {&s.position[i], &s.velocity[i], &s.omega[i]})
      out << fmt::format(" {:.17g} {:.17g} {:.17g}", v->x(), v->y(), v->z());
    out << "\n";
  }
  for (const auto& [name, v] : t) {
    out << "table " << name << " " << v.size() << "\n";
    for (std::size_t k = 0; k < v.size(); ++k) out << fmt::format("{:.17g}\n", v[k]);
  }
}

void read(dem::Scene& s, Table& t) {
  std::ifstream in(reference_file);
  REQUIRE(in.good());
  std::string line, word;
  while (std::getline(in, line) && line.rfind('#', 0) == 0) {
  }
  std::istringstream box(line);
  box >> word >> s.length >> s.width >> s.gravity.x() >> s.gravity.y() >> s.gravity.z();
  REQUIRE(word == "box");
  std::size_t n = 0;
  in >> word >> n;
  REQUIRE(word == "particles");
  s.floor_wall = true;
  for (std::size_t i = 0; i < n; ++i) {
    int sp = 0;
    Eigen::Vector3d x, v, w;
    in >> sp >> x.x() >> x.y() >> x.z() >> v.x() >> v.y() >> v.z() >> w.x() >> w.y() >> w.z();
    s.species.push_back(sp);
    s.position.push_back(x);
    s.velocity.push_back(v);
    s.omega.push_back(w);
  }
  std::string name;
  std::size_t m = 0;
  while (in >> word >> name >> m) {
    REQUIRE(word == "table");
    std::vector<double>& v = t[name];
    v.resize(m);
    for (double& x : v) in >> x;
  }
  REQUIRE(in.eof());
}

}  // namespace

TEST_CASE("stored reference: forces and coarse-grained fields of one chute frame",
          "[reference][dem][cg]") {
  if (const char* mode = std::getenv("SIFT_WRITE_REFERENCE")) {
    dem::Scene s;
    Table results;
    if (std::string(mode) == "cg") {
      read(s, results);
      for (const auto& [name, values] : evaluate(s))
        if (name.rfind("cg.", 0) == 0) results[name] = values;
    } else {
      s = flowing_configuration();
      results = evaluate(s);
    }
    write(s, results);
    WARN("wrote " << reference_file.string());
    return;
  }
  dem::Scene s;
  Table stored;
  read(s, stored);
  REQUIRE(s.position.size() > 200);
  const Table now = evaluate(s);
  REQUIRE(now.size() == stored.size());
  for (const auto& [name, want] : stored) {
    INFO(name);
    REQUIRE(now.count(name) == 1);
    const std::vector<double>& got = now.at(name);
    REQUIRE(got.size() == want.size());
    double scale = 0.0, worst = 0.0;
    for (double x : want) scale = std::max(scale, std::abs(x));
    std::size_t at = 0;
    for (std::size_t k = 0; k < want.size(); ++k)
      if (std::abs(got[k] - want[k]) > worst) worst = std::abs(got[k] - want[k]), at = k;
    INFO("largest difference " << worst << " at " << at << " (stored " << want[at] << ", now "
                               << got[at] << "), largest magnitude " << scale);
    CHECK(worst <= tolerance * std::max(scale, 1e-300));
  }
}
