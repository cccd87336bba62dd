// A real run of another code: LAMMPS (Debian's package) runs the tiny bidisperse chute of
// tests/cli/lammps/chute.in and `sift cg --from lammps` coarse-grains its dumps. Checked against
// LAMMPS's own numbers and conservation laws: the masses per species LAMMPS reports (exactly in
// every frame read, to the profile quadrature in /cg), and the steady window's lithostatic balance
// sigma_zz(z) = int_z^inf rho g cos(theta) dz' within standard errors, reaching the weight per area
// below the base, with the base's shear sigma_xz = weight sin(theta) / A.
// Compiled only where CMake found LAMMPS (SIFT_LMP_EXE); .ci/run fails if it did not run.
#ifdef SIFT_LMP_EXE
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "cli/support/run_sift.hpp"
#include "sift/coupling/interop/frame_source.hpp"
#include "sift/h5/h5.hpp"

namespace fs = std::filesystem;
using namespace sift::coupling;
using sift::small, sift::large, sift::base;
using namespace sift::cg;

TEST_CASE("interop: a real LAMMPS chute coarse-grained by sift cg --from lammps",
          "[slow][interop]") {
  const fs::path dir = scratch_dir("lammps_chute");
  const fs::path script = fs::path(SIFT_SOURCE_DIR) / "tests/cli/lammps/chute.in";
  const fs::path config = fs::path(SIFT_SOURCE_DIR) / "tests/cli/lammps/chute.toml";
  const std::string cmd = "cd " + dir.string() + " && OMP_NUM_THREADS=1 " + SIFT_LMP_EXE + " -in " +
                          script.string() + " -log log.lammps > lammps.out 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);

  // LAMMPS's own count and total mass per group: "sift-check: small N M".
  std::map<std::string, std::pair<long, double>> groups;
  {
    std::ifstream log(dir / "lammps.out");
    std::string line;
    while (std::getline(log, line))
      if (line.rfind("sift-check: ", 0) == 0) {
        std::istringstream w(line.substr(12));
        std::string name;
        long n;
        double m;
        w >> name >> n >> m;
        groups[name] = {n, m};
      }
  }
  REQUIRE(groups.count("small") == 1);
  REQUIRE(groups.count("large") == 1);
  const double m_small = groups["small"].second, m_large = groups["large"].second;
  CHECK(m_small == Approx(groups["small"].first * 1.0).epsilon(1e-9));    // d = 1: mass 1
  CHECK(m_large == Approx(groups["large"].first * 3.375).epsilon(1e-9));  // d = 1.5: 1.5^3

  const std::string atoms = (dir / "atoms.dump").string(), pairs = (dir / "pairs.dump").string();
  const std::string out = (dir / "chute_cg.h5").string();
  const auto r = run_sift("cg --from lammps " + atoms + " --contacts " + pairs + " --config " +
                          config.string() + " -o " + out + " -q");
  INFO(r.output);
  REQUIRE(r.status == 0);

  // Every frame sift reads holds LAMMPS's masses per species, and contacts.
  {
    const auto setup = interop::read_interop_setup(config.string(), {});
    auto src = interop::open_lammps(interop::Format::lammps, {atoms}, {pairs}, setup.io);
    interop::RawFrame raw;
    int frames = 0;
    while (src->next(raw)) {
      const Frame f = interop::to_frame(raw, setup.io, Eigen::Vector3d(0, 0, -1));
      double ms = 0, ml = 0;
      for (std::size_t i = 0; i < f.size(); ++i) {
        if (f.species[i] == small) ms += f.mass[i];
        if (f.species[i] == large) ml += f.mass[i];
      }
      CHECK(ms == Approx(m_small).epsilon(1e-12));
      CHECK(ml == Approx(m_large).epsilon(1e-12));
      CHECK(f.contacts.size() > 50);  // a collisional flow: about 100 contacts per frame
      ++frames;
    }
    CHECK(frames == 81);  // t = 12 to 20 every 0.1
  }

  sift::h5::File file(out, sift::h5::File::Mode::read_only);
  const auto root = file.root();
  const auto z = root.read_double("cg/z");
  const auto steady = root.read_double("cg/steady");
  const auto samples = root.read_double("cg/samples");
  const auto rho_s = root.read_double("cg/rho_s"), rho_l = root.read_double("cg/rho_l");
  const auto rho = root.read_double("cg/rho");
  const auto stress = root.read_double("cg/stress"), stress_se = root.read_double("cg/stress_se");
  const std::size_t nz = z.size(), nw = steady.size();
  const double area = 8.0 * 6.4;  // chute.in's box
  REQUIRE(nw == 5);
  // Per window, the profiles integrate to the masses (the nodes' quadrature of the Lucy kernel:
  // relative error about 1e-6 at dz = w / 5).
  for (std::size_t k = 0; k < nw; ++k) {
    CHECK(samples[k] >= 20);
    double ms = 0, ml = 0;
    for (std::size_t i = 0; i + 1 < nz; ++i) {
      const double dz = z[i + 1] - z[i];
      ms += 0.5 * (rho_s[k * nz + i] + rho_s[k * nz + i + 1]) * dz * area;
      ml += 0.5 * (rho_l[k * nz + i] + rho_l[k * nz + i + 1]) * dz * area;
    }
    CHECK(ms == Approx(m_small).epsilon(1e-5));
    CHECK(ml == Approx(m_large).epsilon(1e-5));
  }
  // The steady window's lithostatic balance. Its standard errors come from 8 blocks of 1 time
  // unit, so the bound is 3.5 se plus 1% of the base pressure for the se's own scatter.
  const std::size_t k = nw - 1;
  REQUIRE(steady[k] == 1.0);
  const double theta = 24.0 * M_PI / 180.0;
  std::vector<double> P(nz, 0.0);
  for (std::size_t i = nz - 1; i-- > 0;)
    P[i] = P[i + 1] +
           0.5 * (rho[k * nz + i] + rho[k * nz + i + 1]) * (z[i + 1] - z[i]) * std::cos(theta);
  const double weight = (m_small + m_large) / area;
  CHECK(P[0] == Approx(weight * std::cos(theta)).epsilon(1e-5));
  int checked = 0;
  for (std::size_t i = 0; i < nz; ++i) {
    const double s = stress[(k * nz + i) * 9 + 8], se = stress_se[(k * nz + i) * 9 + 8];
    INFO("z = " << z[i] << ": sigma_zz " << s << ", lithostatic " << P[i] << ", se " << se);
    CHECK(std::abs(s - P[i]) <= 3.5 * se + 0.01 * P[0]);
    checked += P[i] > 0.2 * P[0];
  }
  CHECK(checked > 40);
  // Below the base (z = -1): the total force of the flow on the base per area is its weight.
  const double szz = stress[k * nz * 9 + 8], szz_se = stress_se[k * nz * 9 + 8];
  const double sxz = stress[k * nz * 9 + 2], sxz_se = stress_se[k * nz * 9 + 2];
  INFO("base: sigma_zz " << szz << " +- " << szz_se << ", sigma_xz " << sxz << " +- " << sxz_se);
  CHECK(std::abs(szz - weight * std::cos(theta)) <= 3 * szz_se);
  CHECK(std::abs(sxz + weight * std::sin(theta)) <= 3 * sxz_se);
  CHECK(root.exists("fit/t"));
  fs::remove_all(dir);
}
#endif
