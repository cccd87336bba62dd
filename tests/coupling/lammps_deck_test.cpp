// The LAMMPS engine's input: every type pair's coefficients, read as LAMMPS reads them (hooke
// normal force k_n delta, mass_velocity damping eta_n m_ij v_n), must give the case's contact
// time and restitution with that pair's reduced mass: the damped oscillator
// m x'' + eta m x' + k_n x = 0 lasts t_c = pi / sqrt(k_n/m - eta^2/4) and rebounds with
// r_c = exp(-eta t_c / 2). The data file must hold the scene's particles exactly.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sift/coupling/lammps/lammps_deck.hpp"
#include "sift/coupling/lammps/lammps_process.hpp"
#include "sift/dem/dem_params.hpp"
#include "sift/species.hpp"
#include "sift/dem/rng.hpp"
#include "sift/dem/scene/chute_scene.hpp"

using namespace sift;
using namespace sift::coupling::lammps;

namespace {

dem::DemParams params() {
  dem::DemParams p;
  p.n_small = 60;
  p.n_large = 8;
  p.size_ratio = 2.0;
  p.length = 10.0;
  p.width = 5.0;
  p.contact_time = 0.02;
  p.restitution = 0.6;
  p.friction = 0.7;
  p.time_step = p.contact_time / 50;
  return p;
}

}  // namespace

TEST_CASE("lammps deck: every pair and wall gives the case's t_c and r_c with its reduced mass",
          "[lammps]") {
  const dem::DemParams p = params();
  const double m_s = 1.0, m_l = 8.0;  // density 6/pi: m = d^3
  const auto all = pair_coeffs(p);
  REQUIRE(all.size() == 7);  // 1-1 1-2 2-2, 1-3 2-3, walls of 1 and 2
  for (const PairCoeffs& c : all) {
    INFO("types " << c.type_i << " " << c.type_j);
    const double mi = c.type_i == 1 ? m_s : m_l;
    const double mj = c.type_j == 1 ? m_s : c.type_j == 2 ? m_l : 0.0;
    // against a frozen base particle (type 3) or the wall (0) LAMMPS uses m_ij = m_i
    const double m = mj > 0 ? mi * mj / (mi + mj) : mi;
    const double omega = std::sqrt(c.kn / m - c.eta_n * c.eta_n / 4);
    const double t_c = M_PI / omega;
    CHECK(t_c == Approx(p.contact_time).epsilon(1e-12));
    CHECK(std::exp(-c.eta_n * t_c / 2) == Approx(p.restitution).epsilon(1e-12));
    CHECK(c.kt / c.kn == Approx(p.tangential_stiffness_ratio).epsilon(1e-14));
    CHECK(c.x_t == p.tangential_damping_ratio);
    CHECK(c.mu == p.friction);
  }
}

TEST_CASE("lammps deck: the data file holds the scene, ids and types shifted by one", "[lammps]") {
  const dem::DemParams p = params();
  dem::Rng rng(p.seed);
  const dem::Scene scene = dem::make_chute_scene(p, rng);
  std::ostringstream out;
  write_data_file(out, scene, p);
  std::istringstream in(out.str());
  std::string line;
  std::size_t atoms = 0;
  while (std::getline(in, line) && line.rfind("Atoms", 0) != 0)
    if (line.find(" atoms") != std::string::npos) atoms = std::stoul(line);
  REQUIRE(atoms == scene.position.size());
  std::getline(in, line);  // blank
  for (std::size_t k = 0; k < atoms; ++k) {
    REQUIRE(std::getline(in, line));
    std::istringstream row(line);
    long id, type;
    double d, rho, x, y, z;
    row >> id >> type >> d >> rho >> x >> y >> z;
    INFO(line);
    CHECK(id == static_cast<long>(k) + 1);
    CHECK(type == scene.species[k] + 1);
    CHECK(d == (scene.species[k] == large ? p.size_ratio : 1.0));
    CHECK(rho * M_PI / 6 == Approx(1.0).epsilon(1e-15));
    CHECK(std::fabs(x - (scene.position[k].x() - scene.length * std::floor(scene.position[k].x() / scene.length))) < 1e-12);
    CHECK(z == scene.position[k].z());
  }
}

TEST_CASE("lammps deck: the input names every type pair, the frozen base and one wall per type",
          "[lammps]") {
  const dem::DemParams p = params();
  dem::Rng rng(p.seed);
  const dem::Scene scene = dem::make_chute_scene(p, rng);
  Segment s;
  s.start_file = "scene.data";
  s.steps = 1000;
  s.dump_every = 50;
  s.atoms_dump = "atoms.dump";
  s.pairs_dump = "pairs.dump";
  s.restart_out = "state.a.restart";
  const std::string deck = input_deck(p, scene, s);
  for (const char* want : {"pair_coeff      1 1 hooke", "pair_coeff      1 2 hooke",
                           "pair_coeff      2 2 hooke", "pair_coeff      1 3 hooke",
                           "pair_coeff      2 3 hooke", "pair_coeff      3 3 hooke",
                           "fix             freeze base freeze", "floor_small small wall/gran",
                           "floor_large large wall/gran", "read_data       scene.data",
                           "run             1000", "write_restart   state.a.restart",
                           "v_wall_fx v_wall_fy v_wall_fz", "exclude type 3 3",
                           // the closing half kick, for restore_step_forces
                           "v_wall_fz fx fy fz tqx tqy tqz",
                           // LAMMPS issue 3022: a list rebuilt before the restart file
                           "undump          pairs\nrun             0 post no\nwrite_restart"}) {
    INFO(want);
    CHECK(deck.find(want) != std::string::npos);
  }
  s.from_restart = true;
  s.start_file = "state.b.restart";
  CHECK(input_deck(p, scene, s).find("read_restart    state.b.restart") != std::string::npos);
}

TEST_CASE("lammps process: OpenMPI refusing root is named with what to set, other output is not",
          "[lammps]") {
  const std::string dir = std::filesystem::temp_directory_path() / "sift_launcher_refusal";
  std::filesystem::create_directories(dir);
  const std::string out = dir + "/lmp.out";
  // The tail of what OpenMPI 4's mpirun prints (the banner the message used to quote).
  std::ofstream(out) << "--------------------------------------------------------------------------\n"
                        "mpirun has detected an attempt to run as root.\n\n"
                        "Running as root is *strongly* discouraged as any mistake (e.g., in\n"
                        "We reiterate our advice against doing so - please proceed at your own risk.\n";
  const std::string why = sift::coupling::lammps::launcher_refusal(out);
  CHECK(why.find("OMPI_ALLOW_RUN_AS_ROOT=1") != std::string::npos);
  std::ofstream(out) << "LAMMPS (29 Sep 2021)\nERROR: Unknown command: frobnicate\n";
  CHECK(sift::coupling::lammps::launcher_refusal(out).empty());
  CHECK(sift::coupling::lammps::launcher_refusal(dir + "/missing.out").empty());
  std::filesystem::remove_all(dir);
}
