// How `sift run` ends when the physics breaks, and a one-species control run: a blow-up stops
// with exit 3 and a message in the case's own units (seconds in an SI case), the progress line
// says "failed", not "done"; a run with no large particles completes with the two-species fits
// and the verdict reported as not applicable (GSL used to abort the process there).
#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "cli/support/run_sift.hpp"
#include "sift/h5/h5.hpp"

namespace fs = std::filesystem;

TEST_CASE("a blown-up SI run stops with exit 3, in seconds, and never reads done", "[slow][cli]") {
  const fs::path dir = scratch_dir("run_blowup");
  const fs::path c = dir / "si.toml";
  std::ofstream(c) << "[dem.units]\nd_s = 0.001\ndensity = 2500.0\ngravity = 9.81\n"
                      "[dem]\nn_small = 150\nsize_ratio = 1.5\nlength = 0.01\nwidth = 0.006\n"
                      "contact_time = 5e-4\nrestitution = 1.0\ntime_step = 4e-4\n"
                      "allow_large_time_step = true\nt_end = 0.5\n[cg]\nsample_interval = 0.001\n";
  const auto r = run_sift("run " + c.string() + " -o " + (dir / "si.h5").string());
  INFO(r.output);
  CHECK(r.status == 3);
  CHECK(r.output.find("blow-up") != std::string::npos);
  // "simulation stopped at t = 0.0123 s (step N)": a time in seconds, below t_end = 0.5 s.
  const auto at = r.output.find("simulation stopped at t = ");
  REQUIRE(at != std::string::npos);
  const std::string rest = r.output.substr(at + 26);
  const double t = std::stod(rest);
  CHECK(t > 0.0);
  CHECK(t < 0.5);
  CHECK(rest.find(" s (step") < rest.find('\n'));
  CHECK(r.output.find("dem: done") == std::string::npos);
  // The progress line is quiet under CI=true; where it prints, the run's end reads "failed".
  if (r.output.find("dem: ") != std::string::npos)
    CHECK(r.output.find("dem: failed at t = ") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "si.h5"));  // nothing under the final name
  fs::remove_all(dir);
}

TEST_CASE("a one-species run completes and reports the two-species fits as not applicable",
          "[slow][cli]") {
  const fs::path dir = scratch_dir("run_one_species");
  const fs::path out = dir / "one.h5";
  const auto r = run_sift("run " + case_path("quick.toml") + " -q -o " + out.string() +
                          " --set dem.n_large=0 --set dem.t_end=60 --set cg.steady_window=[40.0,60.0]"
                          " --set cg.windows.stop=45.0");
  INFO(r.output);
  CHECK(r.status == 0);
  CHECK(r.output.find("not applicable") != std::string::npos);
  sift::h5::File f(out.string(), sift::h5::File::Mode::read_only);
  CHECK(f.root().open_group("compare").attr_string("verdict") == "not applicable");
  CHECK(f.root().open_group("dem").attr_int64("n_large") == 0);
  fs::remove_all(dir);
}

// The time-step guard for damped contacts (dem/integrate/step_stability.hpp) against the engine
// on a whole chute: what check refuses blows up when forced, and the step it names runs.
TEST_CASE("strongly damped contacts: check refuses the step that blows up and names one that "
          "runs", "[slow][cli]") {
  const fs::path dir = scratch_dir("run_damped");
  const std::string short_run = " --set dem.restitution=3e-5 --set dem.t_end=20"
                                " --set cg.steady_window=[10.0,20.0] --set cg.windows.stop=15.0"
                                " --set cg.windows.length=5.0";
  const std::string quick = case_path("quick.toml");
  auto r = run_sift("check " + quick + short_run);
  INFO(r.output);
  REQUIRE(r.status == 2);
  const auto at = r.output.find("\"tc/N\" with N >= ");
  REQUIRE(at != std::string::npos);
  const int n = std::stoi(r.output.substr(at + 17));
  CHECK(n > 50);  // t_c/50 is refused
  // Forced past the guard, t_c/50 blows up within a few units of time (measured: t = 4.8).
  r = run_sift("run " + quick + " -q" + short_run + " --set dem.allow_large_time_step=true -o " +
               (dir / "forced.h5").string());
  CHECK(r.status == 3);
  CHECK(r.output.find("blow-up") != std::string::npos);
  // The step the guard names runs to the end.
  r = run_sift("run " + quick + " -q" + short_run + " --set 'dem.time_step=\"tc/" + std::to_string(n) +
               "\"' -o " + (dir / "named.h5").string());
  CHECK((r.status == 0 || r.status == 1));  // 1: the verdict (20 time units do not segregate)
  CHECK(fs::exists(dir / "named.h5"));
  fs::remove_all(dir);
}
