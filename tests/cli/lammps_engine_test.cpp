// dem.engine = "lammps": what LAMMPS cannot do is refused by `sift check` (and so by `sift run`)
// with exit 2 naming the key, before anything starts; a missing lmp is named by check (the case
// file itself stays readable where there is none, e.g. by `sift cg RUN.h5`); --ranks belongs
// to the LAMMPS engine.
#include <catch2/catch.hpp>

#include <string>

#include "cli/support/run_sift.hpp"

namespace {

SiftResult check_lammps(const std::string& more, const std::string& env = "") {
  return run_command(env + " " + std::string(SIFT_EXE) + " check " + case_path("quick.toml") +
                     " --set 'dem.engine=\"lammps\"' " + more + " 2>&1");
}

}  // namespace

TEST_CASE("lammps engine: unsupported settings are refused naming the key", "[cli][lammps]") {
  struct Bad {
    std::string set, key;
  };
  const Bad bad[] = {
      {"--set dem.settle_speed=0.5", "dem.settle_speed"},
      {"--set output.frames_interval=1.0", "output.frames_interval"},
      {"--set cg.sample_interval=0.1001", "cg.sample_interval"},  // 250.25 time steps
      {"--set dem.tangential_stiffness_ratio=0.0", "dem.tangential_stiffness_ratio"},
      {"--set 'dem.lever_arm=\"contact\"'", "dem.lever_arm"},  // pair granular has one lever arm
  };
  for (const auto& b : bad) {
    const auto r = check_lammps(b.set, "SIFT_LMP=/bin/true");
    INFO(b.set << "\n" << r.output);
    CHECK(r.status == 2);
    CHECK(has(r.output, "key '" + b.key + "'"));
    CHECK(has(r.output, "lammps"));
  }
  SECTION("a missing lmp names the engine key and the package") {
    const auto r = check_lammps("", "SIFT_LMP=/nonexistent/lmp");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(has(r.output, "key 'dem.engine'"));
    CHECK(has(r.output, "install-deps --with-lammps"));
  }
  SECTION("LAMMPS's own lever arm may be named") {
    const auto r = check_lammps("--set 'dem.lever_arm=\"lammps\"'", "SIFT_LMP=/bin/true");
    INFO(r.output);
    CHECK(r.status == 0);
  }
  SECTION("the quick case itself is accepted") {
    const auto r = check_lammps("", "SIFT_LMP=/bin/true");
    INFO(r.output);
    CHECK(r.status == 0);
  }
}

TEST_CASE("lammps engine: --ranks with sift's own engine is refused", "[cli][lammps]") {
  const auto dir = scratch_dir("ranks");
  const auto r = run_sift("run " + case_path("quick.toml") + " --ranks 2 -q -o " +
                          (dir / "x.h5").string());
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(has(r.output, "--ranks"));
  CHECK_FALSE(std::filesystem::exists(dir / "x.h5.partial"));
}
