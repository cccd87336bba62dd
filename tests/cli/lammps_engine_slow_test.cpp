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
#include <map>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <thread>

#include "cli/support/run_sift.hpp"
#include "sift/coupling/interop/frame_source.hpp"
#include "sift/coupling/lammps/lammps_deck.hpp"
#include "sift/coupling/lammps/lammps_process.hpp"
#include "sift/coupling/lammps/step_forces.hpp"
#include "sift/dem/contact/linear_spring_dashpot.hpp"
#include "sift/dem/engine.hpp"
#include "sift/h5/h5.hpp"

namespace fs = std::filesystem;
using sift::h5::File;

namespace {
using sift::small, sift::large, sift::base;

// OpenMPI refuses root without these; the tests run as whoever CI is.
const std::string env = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ";
// The quick chute for 60 time units: a few seconds of LAMMPS.
const std::string short_quick = " --set 'dem.engine=\"lammps\"' --set dem.t_end=60.0 "
                                "--set cg.steady_window=[30.0,60.0] --set cg.windows.stop=50.0 "
                                "--set cg.windows.length=10.0 ";

struct Body {
  Eigen::Vector3d x, v, w;
};

// LAMMPS on a scene for n steps from the data file and deck sift writes (dumps at steps 0 and
// n, as atoms.dump and pairs.dump), with `extra` appended to the deck; `ranks` MPI ranks.
void run_lammps(const sift::dem::DemParams& p, const sift::dem::Scene& s, long long n,
                const fs::path& dir, const std::string& extra, int ranks = 1) {
  using namespace sift;
  {
    std::ofstream d(dir / "scene.data");
    coupling::lammps::write_data_file(d, s, p);
    coupling::lammps::Segment seg;
    seg.start_file = "scene.data";
    seg.steps = seg.dump_every = n;
    seg.atoms_dump = "atoms.dump", seg.pairs_dump = "pairs.dump", seg.restart_out = "end.restart";
    std::ofstream in(dir / "scene.in");
    in << coupling::lammps::input_deck(p, s, seg) << extra;
  }
  std::string cmd;
  for (const auto& w : coupling::lammps::lmp_command(SIFT_LMP_EXE, ranks, "scene.in", "log.lammps"))
    cmd += "'" + w + "' ";
  const auto r = run_command("cd " + dir.string() + " && " + env + cmd + "-screen none 2>&1");
  INFO(r.output);
  REQUIRE(r.status == 0);
}

// A scene run for n steps on both engines: the positions, velocities and spins of the flowing
// particles afterwards, sift's then LAMMPS's.
std::pair<std::vector<Body>, std::vector<Body>> run_on_both(const sift::dem::DemParams& p,
                                                            const sift::dem::Scene& s,
                                                            long long n, const fs::path& dir) {
  sift::dem::Engine e(p, s);
  e.advance(n);
  std::vector<Body> a;
  const auto x = e.positions(), v = e.velocities(), w = e.angular_velocities();
  for (std::size_t i = 0; i < s.species.size(); ++i)
    if (s.species[i] != base) a.push_back({x[i], v[i], w[i]});
  run_lammps(p, s, n, dir,
             "write_dump flow custom final.dump id x y z vx vy vz omegax omegay omegaz modify "
             "sort id format float %.17g\n");
  std::ifstream dump(dir / "final.dump");
  std::string line;
  while (std::getline(dump, line) && line.rfind("ITEM: ATOMS", 0) != 0) {
  }
  std::vector<Body> b(a.size());  // ids 1..n_flow: a scene lists its flowing particles first
  for (std::size_t i = 0; i < a.size(); ++i) {
    long id;
    dump >> id;
    Body& y = b.at(id - 1);
    dump >> y.x.x() >> y.x.y() >> y.x.z() >> y.v.x() >> y.v.y() >> y.v.z() >> y.w.x() >>
        y.w.y() >> y.w.z();
  }
  REQUIRE(dump);
  return {a, b};
}

struct Bodies {
  sift::dem::Scene scene;
  void add(int sp, Eigen::Vector3d x, Eigen::Vector3d v, Eigen::Vector3d w) {
    scene.position.push_back(x), scene.velocity.push_back(v), scene.omega.push_back(w);
    scene.species.push_back(sp);
  }
};

sift::dem::DemParams collision_params(double contact_time, sift::dem::LeverArm lever) {
  sift::dem::DemParams p;
  p.contact_time = contact_time;
  p.restitution = 0.6;
  p.friction = 0.5;
  p.time_step = p.contact_time / 50;
  p.size_ratio = 1.5;
  p.lever_arm = lever;
  return p;
}

// One oblique collision of a small and a large particle, both spinning.
std::pair<std::vector<Body>, std::vector<Body>> collide_on_both(double contact_time,
                                                                 sift::dem::LeverArm lever,
                                                                 const fs::path& dir) {
  const auto p = collision_params(contact_time, lever);
  Bodies b;
  b.scene.length = b.scene.width = 20;
  b.scene.gravity = {0, 0, -1e-12};
  b.scene.floor_wall = false;
  b.add(small, {9.0, 10, 10}, {1, 0, 0.3}, {0, 10, 3});
  b.add(large, {10.3, 10.2, 10.25}, {-0.5, 0, 0}, {2, 0, 0});
  const long long n = std::llround(8 * p.contact_time / p.time_step) + 100;  // well past contact
  return run_on_both(p, b.scene, n, dir);
}

// Lasting contacts under gravity: a small particle thrown spinning onto the floor wall, where it
// slides, then rolls; a large one dropped off-centre onto a base particle, rolling off it (the
// contact normal turns, so the spring is turned with it) onto the wall; a small one resting on
// two base particles while a large one lands on it.
std::pair<std::vector<Body>, std::vector<Body>> lasting_contacts_on_both(const fs::path& dir) {
  using sift::dem::LeverArm;
  auto p = collision_params(0.02, LeverArm::lammps);
  p.friction = 0.4;
  Bodies b;
  b.scene.length = b.scene.width = 20;
  b.scene.gravity = {std::sin(0.3), 0, -std::cos(0.3)};
  b.scene.floor_wall = true;
  b.add(small, {2, 2, 0.8}, {1.5, 0.5, -0.5}, {5, -8, 2});
  b.add(small, {6, 10, 1.4}, {0, 0, 0}, {0, 0, 0});
  b.add(large, {10, 10, 2.2}, {0, 0.1, 0}, {0, 0, 1});
  b.add(large, {6.05, 10.1, 2.75}, {0, 0, -0.2}, {1, 0, 0});
  b.add(base, {10.2, 10.1, 0.5}, {0, 0, 0}, {0, 0, 0});
  b.add(base, {5.5, 10, 0.5}, {0, 0, 0}, {0, 0, 0});
  b.add(base, {6.5, 10, 0.5}, {0, 0, 0}, {0, 0, 0});
  const long long n = std::llround(3.0 / p.time_step);  // 3 time units: 150 contact times
  return run_on_both(p, b.scene, n, dir);
}

// The flowing quick chute: sift's engine run from the case's start for `flow` time units, as a
// scene (springs are not carried: both engines start with fresh contacts).
sift::dem::Scene flowing_chute(sift::dem::DemParams p, double flow) {
  sift::dem::Engine e(p);
  e.advance(std::llround(flow / p.time_step));
  sift::dem::Scene s;
  s.length = e.length(), s.width = e.width(), s.gravity = e.gravity(), s.floor_wall = true;
  const auto x = e.positions(), v = e.velocities(), w = e.angular_velocities();
  const auto sp = e.species();
  for (std::size_t k = 0; k < x.size(); ++k) {
    Eigen::Vector3d xk = x[k];
    xk.x() -= s.length * std::floor(xk.x() / s.length);
    xk.y() -= s.width * std::floor(xk.y() / s.width);
    s.position.push_back(xk), s.velocity.push_back(v[k]), s.omega.push_back(w[k]);
    s.species.push_back(sp[k]);
  }
  return s;
}

// Positions compared modulo the periodic box (LAMMPS dumps wrapped ones).
double largest_difference(const std::vector<Body>& a, const std::vector<Body>& b,
                          double lx = 1e300, double ly = 1e300) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    Eigen::Vector3d dx = a[i].x - b[i].x;
    dx.x() -= lx * std::round(dx.x() / lx);
    dx.y() -= ly * std::round(dx.y() / ly);
    d = std::max({d, dx.cwiseAbs().maxCoeff(),
                  (a[i].v - b[i].v).cwiseAbs().maxCoeff(),
                  0.5 * (a[i].w - b[i].w).cwiseAbs().maxCoeff()});  // w in velocity units (a = 0.5)
  }
  return d;
}

}  // namespace

TEST_CASE("lammps engine: one oblique collision with spin, the same on both engines but for the "
          "lever arm of the relative velocity",
          "[slow][lammps]") {
  // LAMMPS's pair granular takes the rolling part of the relative velocity with the full radii,
  // DESIGN §2 (sift) with a - delta/2: the engines must agree to O(delta/a), and the difference
  // must grow with the overlap (10x softer contacts, about 3x deeper overlaps).
  using sift::dem::LeverArm;
  const fs::path dir = scratch_dir("lammps_two");
  const auto [a1, b1] = collide_on_both(0.02, LeverArm::contact_point, dir);
  const auto [a2, b2] = collide_on_both(0.2, LeverArm::contact_point, dir);
  const double stiff = largest_difference(a1, b1), soft = largest_difference(a2, b2);
  INFO("largest difference: t_c = 0.02: " << stiff << ", t_c = 0.2: " << soft);
  CHECK(stiff < 2e-3);            // speeds ~1: agreement to 0.2% at delta/d ~ 0.5%
  CHECK(soft > 3 * stiff);        // and it scales with the overlap
  CHECK(a1[0].v.x() < 0);         // the collision happened (particle 0 bounced back)

  // With LAMMPS's lever arm nothing in the law differs: what is left is LAMMPS's tolerance on
  // turning the spring (1e-10 of the Coulomb bound) and the order of floating-point sums.
  const auto [a3, b3] = collide_on_both(0.2, LeverArm::lammps, dir);
  const double same = largest_difference(a3, b3);
  INFO("largest difference, lever arm \"lammps\", t_c = 0.2: " << same);
  CHECK(same < 1e-9);  // measured 9e-16
  fs::remove_all(dir);
}

TEST_CASE("lammps engine: with LAMMPS's lever arm, sift's engine moves the particles as LAMMPS "
          "does, to round-off",
          "[slow][lammps]") {
  using sift::dem::LeverArm;
  const fs::path dir = scratch_dir("lammps_same");
  SECTION("lasting contacts: sliding and rolling on the floor wall, rolling off a base particle") {
    const auto [a, b] = lasting_contacts_on_both(dir);
    const double d = largest_difference(a, b);
    std::ostringstream where;
    for (std::size_t i = 0; i < a.size(); ++i)
      where << "particle " << i << ": sift x " << a[i].x.transpose() << " v "
            << a[i].v.transpose() << "; lammps x " << b[i].x.transpose() << "\n";
    INFO(where.str() << "largest difference after 150 contact times: " << d);
    CHECK(a[0].x.x() > 4);  // the thrown particle slid and rolled down the tilted floor
    CHECK(a[1].x.z() < 0.6);  // the one on the base particles was knocked off onto the floor
    CHECK(d < 1e-8);          // measured 1.1e-10
  }
  SECTION("a chute of 1300 particles set off from rest: neighbour lists, walls, base, periodic "
          "images") {
    // From rest, so that both start from the same forces (no spring has history yet). The
    // difference then grows from round-off as chaos does, 50-100x per 1000 steps
    // (docs/engines.md); a difference in the law or the lists would show at once, far above it.
    sift::dem::DemParams p;  // the defaults: 1296 particles, t_c = 0.005, dt = t_c/50
    auto scene = flowing_chute(p, 8.0);
    for (auto& v : scene.velocity) v.setZero();
    for (auto& v : scene.omega) v.setZero();
    p.lever_arm = LeverArm::lammps;
    const auto [a, b] = run_on_both(p, scene, 1000, dir);  // 20 t_c, about 30 list rebuilds
    const double d = largest_difference(a, b, scene.length, scene.width);
    INFO("largest difference after 1000 steps: " << d);
    CHECK(d < 1e-7);
  }
  fs::remove_all(dir);
}

TEST_CASE("lammps engine: the contact forces taken from LAMMPS's dumps are those of the step",
          "[slow][lammps]") {
  // pair/local evaluates the contacts again after the closing half kick, with v(t + dt) for this
  // rank's atoms and v(t + dt/2) for ghosts; restore_step_forces undoes both. Compared contact by
  // contact with the forces sift's engine used in the same step, on 1 and 2 ranks (2 ranks have
  // ghosts of the other rank's atoms besides the periodic images).
  using sift::dem::LeverArm;
  const fs::path dir = scratch_dir("lammps_forces");
  sift::dem::DemParams p;
  auto scene = flowing_chute(p, 8.0);
  for (auto& v : scene.velocity) v.setZero();
  for (auto& v : scene.omega) v.setZero();
  p.lever_arm = LeverArm::lammps;
  const long long n = 300;
  sift::dem::Engine e(p, scene);
  e.advance(n);
  std::map<std::pair<int, int>, Eigen::Vector3d> step;  // force on the lower id
  e.for_each_contact([&](int i, int j, const Eigen::Vector3d& f, const Eigen::Vector3d&) {
    if (j == sift::dem::Engine::floor_wall_id) step[{i, -1}] = f;
    else if (i < j) step[{i, j}] = f;
    else step[{j, i}] = -f;
  });
  double typical = 0;
  for (const auto& [k, f] : step) typical += f.norm() / static_cast<double>(step.size());
  for (int ranks : {1, 2}) {
    run_lammps(p, scene, n, dir, "", ranks);
    sift::coupling::interop::InteropConfig io;
    io.species = {{1, small}, {2, large}, {3, base}};
    io.density[-1] = 6.0 / M_PI;
    io.time_step = p.time_step;
    const auto src = sift::coupling::interop::open_lammps(
        sift::coupling::interop::Format::lammps, {(dir / "atoms.dump").string()},
        {(dir / "pairs.dump").string()}, io);
    sift::coupling::interop::RawFrame raw;
    REQUIRE(src->next(raw));  // step 0
    REQUIRE(src->next(raw));  // step n
    const auto dumped = raw;
    sift::coupling::lammps::restore_step_forces(raw, p);
    REQUIRE(raw.contacts.size() == step.size());
    double err = 0, err_dumped = 0, sum = 0;
    int off = 0, sliding = 0;
    for (std::size_t k = 0; k < raw.contacts.size(); ++k) {
      const auto& c = raw.contacts[k];
      int i = static_cast<int>(c.id_i) - 1, j = c.id_j < 0 ? -1 : static_cast<int>(c.id_j) - 1;
      Eigen::Vector3d f = c.force, fd = dumped.contacts[k].force;
      if (j >= 0 && j < i) std::swap(i, j), f = -f, fd = -fd;
      const auto it = step.find({i, j});
      REQUIRE(it != step.end());
      const double fn_d = (dumped.contacts[k].force - dumped.contacts[k].tangential).norm();
      sliding += c.id_j >= 0 && dumped.contacts[k].tangential.norm() >= 0.999999 * p.friction * fn_d;
      err += (f - it->second).norm();
      err_dumped += (fd - it->second).norm();
      sum += it->second.norm();
      off += (f - it->second).norm() > 1e-7 * typical;
    }
    INFO(ranks << " rank(s), " << step.size() << " contacts (" << sliding
               << " pairs sliding in the dump): summed force error " << err / sum
               << " (dumped: " << err_dumped / sum << "), " << off << " contacts off");
    CHECK(sliding > 10);  // the Coulomb branch is exercised
    CHECK(err_dumped / sum > 1e-3);  // the dumped forces are not the step's (measured 2.2e-3)
    CHECK(err / sum < 1e-5);         // the restored ones are (measured 5.8e-7)
    // Off: a contact that slides in the dump but not in the step, where the spring's length is
    // not in the dump; 2 of 970 here.
    CHECK(off < 0.01 * static_cast<double>(step.size()));
  }
  fs::remove_all(dir);
}

TEST_CASE("lammps engine: a run with LAMMPS's lever arm gives sift's run file, to round-off",
          "[slow][lammps]") {
  // The whole path: the deck, the dumps, restore_step_forces, the samples on one lattice from
  // t = 0, the floor wall's forces, the coarse-graining. One segment of 2 time units (5000 steps)
  // from a dense start, short enough that round-off does not grow into chaos.
  const fs::path dir = scratch_dir("lammps_same_run");
  const std::string set = " --set 'dem.lever_arm=\"lammps\"' --set dem.fill_fraction=0.35 "
                          "--set dem.t_end=2.0 --set cg.sample_interval=0.02 "
                          "--set cg.steady_window=[1.0,2.0] --set cg.windows.start=0.0 "
                          "--set cg.windows.stop=0.0 --set cg.windows.length=2.0 -q -o ";
  const std::string quick = SIFT_EXE + std::string(" run ") + case_path("quick.toml");
  const auto a = run_command("CI=true " + quick + set + (dir / "sift.h5").string() + " 2>&1");
  const auto b = run_command(env + "CI=true " + quick + " --set 'dem.engine=\"lammps\"'" + set +
                             (dir / "lammps.h5").string() + " 2>&1");
  INFO(a.output << b.output);
  REQUIRE((a.status == 0 || a.status == 1));
  REQUIRE((b.status == 0 || b.status == 1));
  File fa((dir / "sift.h5").string(), File::Mode::read_only);
  File fb((dir / "lammps.h5").string(), File::Mode::read_only);
  CHECK(fa.root().read_double("cg/samples") == fb.root().read_double("cg/samples"));
  for (const char* name : {"cg/velocity", "cg/velocity_l", "cg/rho", "cg/phi_l",
                           "cg/kinetic_stress", "cg/contact_stress", "cg/contact_stress_s",
                           "cg/contact_stress_l", "cg/stress"}) {
    const auto x = fa.root().read_double(name), y = fb.root().read_double(name);
    REQUIRE(x.size() == y.size());
    double scale = 0, diff = 0;
    for (std::size_t k = 0; k < x.size(); ++k)
      if (std::isfinite(x[k]) && std::isfinite(y[k]))
        scale = std::max(scale, std::abs(x[k])), diff = std::max(diff, std::abs(x[k] - y[k]));
    INFO(name << ": largest difference " << diff << " of largest value " << scale);
    CHECK(scale > 0);
    CHECK(diff <= 1e-7 * scale);  // measured 2e-10 (contact stress) and below
  }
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

// Processes whose working directory is `dir` (lmp runs in the run's work folder).
int processes_in(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), ::isdigit)) continue;
    std::error_code ec2;
    const fs::path cwd = fs::read_symlink(e.path() / "cwd", ec2);
    if (!ec2 && cwd == dir) ++n;
  }
  return n;
}

TEST_CASE("lammps engine: a sift killed outright takes lmp with it, and its run resumes",
          "[slow][lammps]") {
  const fs::path dir = scratch_dir("lammps_killed");
  const std::string out = (dir / "k.h5").string();
  const std::string cmd = env + "CI=true " + SIFT_EXE + " run " + case_path("quick.toml") +
                          short_quick + "-q -o " + out;
  const auto bg = run_command("(" + cmd + " > " + (dir / "k.out").string() + " 2>&1 & echo $! > " +
                              (dir / "k.pid").string() + ")");
  REQUIRE(bg.status == 0);
  // Killed while lmp runs its second segment: the first one's checkpoint exists.
  for (int i = 0; i < 600 && !fs::exists(dir / "k.ckpt.h5"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  REQUIRE(fs::exists(dir / "k.ckpt.h5"));
  const fs::path work = fs::canonical(dir / "k.lammps");
  for (int i = 0; i < 200 && processes_in(work) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  run_command("kill -KILL $(cat " + (dir / "k.pid").string() + ")");
  // lmp gets SIGTERM when sift dies (it ran on, writing into k.lammps/, before).
  for (int i = 0; i < 30 && processes_in(work) > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  CHECK(processes_in(work) == 0);
  // The .partial was on disk before LAMMPS started (a 96-byte stub --resume could not open).
  CHECK(fs::file_size(out + ".partial") > 1024);
  const auto again = run_command(cmd + " --resume 2>&1");
  INFO(again.output);
  CHECK((again.status == 0 || again.status == 1));
  CHECK(fs::exists(out));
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
