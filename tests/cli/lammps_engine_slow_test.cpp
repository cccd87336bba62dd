// dem.engine = "lammps" end to end, with Debian's lmp (compiled only where CMake found it; CI
// installs it): the run file of sift's engine with the floor wall's forces in the stress (the
// weight of the pile per area below the base, as Newton's third law demands of a steady or
// arrested layer), --resume after a SIGTERM continuing to the same numbers bit for bit (LAMMPS
// restarts at the same segment boundaries), and `sift crosscheck` agreeing on a small chute and
// disagreeing when the LAMMPS side is given another friction.
#ifdef SIFT_LMP_EXE
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "cli/support/run_sift.hpp"
#include "sift/coupling/lammps/lammps_deck.hpp"
#include "sift/dem/engine.hpp"
#include "sift/h5/h5.hpp"

namespace fs = std::filesystem;
using sift::h5::File;

namespace {

// OpenMPI refuses root without these; the tests run as whoever CI is.
const std::string env = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ";
// The quick chute for 60 time units: a few seconds of LAMMPS.
const std::string short_quick = " --set 'dem.engine=\"lammps\"' --set dem.t_end=60.0 "
                                "--set cg.steady_window=[30.0,60.0] --set cg.windows.stop=50.0 "
                                "--set cg.windows.length=10.0 ";

struct Body {
  Eigen::Vector3d v, w;
};

// One oblique collision of a small and a large particle, both spinning, on both engines from
// the same deck sift writes: the velocities and spins after it.
std::pair<std::vector<Body>, std::vector<Body>> collide_on_both(double contact_time,
                                                                 const fs::path& dir) {
  using namespace sift;
  dem::DemParams p;
  p.contact_time = contact_time;
  p.restitution = 0.6;
  p.friction = 0.5;
  p.time_step = p.contact_time / 50;
  p.size_ratio = 1.5;
  dem::Scene s;
  s.length = s.width = 20;
  s.gravity = {0, 0, -1e-12};
  s.floor_wall = false;
  auto add = [&](int sp, Eigen::Vector3d x, Eigen::Vector3d v, Eigen::Vector3d w) {
    s.position.push_back(x), s.velocity.push_back(v), s.omega.push_back(w), s.species.push_back(sp);
  };
  add(small, {9.0, 10, 10}, {1, 0, 0.3}, {0, 10, 3});
  add(large, {10.3, 10.2, 10.25}, {-0.5, 0, 0}, {2, 0, 0});
  const long long n = std::llround(8 * p.contact_time / p.time_step) + 100;  // well past contact
  dem::Engine e(p, s);
  e.advance(n);
  std::vector<Body> a;
  for (int i = 0; i < 2; ++i) a.push_back({e.velocities()[i], e.angular_velocities()[i]});
  {
    std::ofstream d(dir / "scene.data");
    coupling::lammps::write_data_file(d, s, p);
    coupling::lammps::Segment seg;
    seg.start_file = "scene.data";
    seg.steps = seg.dump_every = n;
    seg.atoms_dump = "a.dump", seg.pairs_dump = "p.dump", seg.restart_out = "r.restart";
    std::ofstream in(dir / "two.in");
    in << coupling::lammps::input_deck(p, s, seg)
       << "write_dump all custom final.dump id vx vy vz omegax omegay omegaz modify sort id "
          "format float %.15g\n";
  }
  const auto r = run_command("cd " + dir.string() + " && " + SIFT_LMP_EXE +
                             " -in two.in -log none -screen none 2>&1");
  INFO(r.output);
  REQUIRE(r.status == 0);
  std::ifstream dump(dir / "final.dump");
  std::string line;
  while (std::getline(dump, line) && line.rfind("ITEM: ATOMS", 0) != 0) {
  }
  std::vector<Body> b(2);
  for (int i = 0; i < 2; ++i) {
    long id;
    dump >> id;
    Body& x = b.at(id - 1);
    dump >> x.v.x() >> x.v.y() >> x.v.z() >> x.w.x() >> x.w.y() >> x.w.z();
  }
  return {a, b};
}

double largest_difference(const std::vector<Body>& a, const std::vector<Body>& b) {
  double d = 0;
  for (int i = 0; i < 2; ++i)
    d = std::max({d, (a[i].v - b[i].v).cwiseAbs().maxCoeff(),
                  0.5 * (a[i].w - b[i].w).cwiseAbs().maxCoeff()});  // w in velocity units (a = 0.5)
  return d;
}

}  // namespace

TEST_CASE("lammps engine: one oblique collision with spin, the same on both engines but for the "
          "lever arm of the relative velocity",
          "[slow][lammps]") {
  // LAMMPS's pair granular takes the rolling part of the relative velocity with the full radii,
  // DESIGN §2 (sift) with a - delta/2: the engines must agree to O(delta/a), and the difference
  // must grow with the overlap (10x softer contacts, about 3x deeper overlaps).
  const fs::path dir = scratch_dir("lammps_two");
  const auto [a1, b1] = collide_on_both(0.02, dir);
  const auto [a2, b2] = collide_on_both(0.2, dir);
  const double stiff = largest_difference(a1, b1), soft = largest_difference(a2, b2);
  INFO("largest difference: t_c = 0.02: " << stiff << ", t_c = 0.2: " << soft);
  CHECK(stiff < 2e-3);            // speeds ~1: agreement to 0.2% at delta/d ~ 0.5%
  CHECK(soft > 3 * stiff);        // and it scales with the overlap
  CHECK(a1[0].v.x() < 0);         // the collision happened (particle 0 bounced back)
  fs::remove_all(dir);
}

TEST_CASE("lammps engine: sift run's run file, the floor wall's forces in the base stress",
          "[slow][lammps]") {
  const fs::path dir = scratch_dir("lammps_run");
  const std::string out = (dir / "q.h5").string();
  const auto r = run_command(env + "CI=true " + SIFT_EXE + " run " + case_path("quick.toml") +
                             short_quick + "-q -o " + out + " 2>&1");
  INFO(r.output);
  REQUIRE((r.status == 0 || r.status == 1));  // a verdict either way: the flow may arrest
  File f(out, File::Mode::read_only);
  const auto root = f.root();
  for (const char* g : {"cg", "fit", "compare", "dem"}) CHECK(root.exists(g));
  const auto dem = root.open_group("dem");
  CHECK(dem.attr_string("engine") == "lammps");
  CHECK(dem.attr_string("engine_version").rfind("LAMMPS (", 0) == 0);
  CHECK(dem.attr_int64("ranks") == 1);
  CHECK(has(r.output, "of lammps (LAMMPS ("));
  CHECK(!fs::exists(dir / "q.lammps" / "atoms.dump"));  // consumed dumps are removed

  // Below the base the stress is the weight of everything above per area: the flowing particles
  // press on base particles and on the floor wall (fix wall/gran's forces, dumped per atom);
  // without the wall's share sigma_zz would fall short by what the wall carries.
  const auto z = root.read_double("cg/z"), steady = root.read_double("cg/steady");
  const auto stress = root.read_double("cg/stress"), stress_se = root.read_double("cg/stress_se");
  const std::size_t nz = z.size(), k = steady.size() - 1;
  REQUIRE(steady[k] == 1.0);
  const double n_small = dem.attr_double("n_small"), n_large = dem.attr_double("n_large");
  const double weight = (n_small + n_large * 8.0) / (dem.attr_double("Lx") * dem.attr_double("Ly"));
  const double theta = dem.attr_double("angle") * M_PI / 180.0;
  const double szz = stress[k * nz * 9 + 8], szz_se = stress_se[k * nz * 9 + 8];
  const double sxz = stress[k * nz * 9 + 2], sxz_se = stress_se[k * nz * 9 + 2];
  INFO("z = " << z[0] << ": sigma_zz " << szz << " +- " << szz_se << " vs " << weight * std::cos(theta)
              << ", sigma_xz " << sxz << " +- " << sxz_se << " vs " << -weight * std::sin(theta));
  CHECK(std::abs(szz - weight * std::cos(theta)) <= 3 * szz_se + 0.01 * weight);
  CHECK(std::abs(sxz + weight * std::sin(theta)) <= 3 * sxz_se + 0.01 * weight);

  SECTION("an interrupted run resumes to the same numbers, bit for bit") {
    const std::string out2 = (dir / "r.h5").string();
    const std::string cmd = env + "CI=true " + SIFT_EXE + " run " + case_path("quick.toml") +
                            short_quick + "-q -o " + out2;
    // Started in the background and sent SIGTERM once its first checkpoint (one segment) exists.
    const auto bg = run_command("(" + cmd + " > " + (dir / "r.out").string() +
                                " 2>&1 & echo $! > " + (dir / "r.pid").string() + ")");
    REQUIRE(bg.status == 0);
    const fs::path ckpt = dir / "r.ckpt.h5";
    for (int i = 0; i < 600 && !fs::exists(ckpt); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    REQUIRE(fs::exists(ckpt));
    run_command("kill -TERM $(cat " + (dir / "r.pid").string() + ")");
    for (int i = 0; i < 600 && run_command("kill -0 $(cat " + (dir / "r.pid").string() + ") 2>/dev/null").status == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const std::string first = slurp(dir / "r.out");
    INFO(first);
    CHECK(has(first, "interrupted"));
    CHECK(!fs::exists(out2));
    const auto again = run_command(cmd + " --resume 2>&1");
    INFO(again.output);
    REQUIRE((again.status == 0 || again.status == 1));
    File g(out2, File::Mode::read_only);
    for (const char* name : {"cg/phi_l", "cg/velocity", "cg/stress", "fit/com_l"})
      CHECK(g.root().read_double(name) == root.read_double(name));
  }
  fs::remove_all(dir);
}

TEST_CASE("sift crosscheck: the engines agree on a small chute, and the check can fail",
          "[slow][lammps][crosscheck]") {
  // Three seeds a side: one realisation of a small chute's mean velocity scatters by more than
  // its block errors (docs/engines.md), so agreement is judged against the seed spread.
  const fs::path dir = scratch_dir("crosscheck");
  const std::string base = env + "CI=true " + SIFT_EXE + " crosscheck " +
                           case_path("crosscheck.toml") + " -q --no-plots -o " + dir.string() + " ";
  const auto same = run_command(base + "--seeds 3 2>&1");
  INFO(same.output);
  CHECK(same.status == 0);
  CHECK(has(same.output, "Verdict: **agree**"));
  CHECK(fs::exists(dir / "summary.md"));
  for (int seed = 1; seed <= 3; ++seed)
    for (const char* engine : {"sift", "lammps"})
      CHECK(fs::exists(dir / (std::string(engine) + "-seed-" + std::to_string(seed) + ".h5")));
  // LAMMPS given friction 0.4 against sift's 0.8 (sift's seed-1 run is reused): disagree.
  const auto differ = run_command(base + "--set-lammps dem.friction=0.4 2>&1");
  INFO(differ.output);
  CHECK(differ.status == 1);
  CHECK(has(differ.output, "Verdict: **disagree**"));
  CHECK(has(differ.output, "dem.friction=0.4"));
  CHECK(fs::exists(dir / "lammps-seed-1-changed.h5"));
  fs::remove_all(dir);
}
#endif
