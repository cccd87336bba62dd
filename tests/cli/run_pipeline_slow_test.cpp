// The whole pipeline on CI's quick case: every output exists, the large particles rise, the fits
// are finite, and an interrupted run resumed from its checkpoint ends bitwise where an
// uninterrupted one does.
#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>
#include <unistd.h>

#include "cli/support/run_sift.hpp"
#include "sift/h5/h5.hpp"

namespace fs = std::filesystem;

namespace {
std::string case_path(const std::string& name) {
  return std::string(SIFT_SOURCE_DIR) + "/cases/" + name;
}
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("sift_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST_CASE("sift run on the quick case writes every output and the large particles rise", "[slow][pipeline]") {
  const fs::path dir = scratch("quick");
  const std::string out = (dir / "quick.h5").string();
  const auto r = run_sift("run " + case_path("quick.toml") + " -o " + out + " -q");
  INFO(r.output);
  REQUIRE((r.status == 0 || r.status == 1));  // a verdict either way, never an error
  REQUIRE(fs::exists(out));
  CHECK_FALSE(fs::exists(out + ".partial"));
  sift::h5::File f(out, sift::h5::File::Mode::read_only);
  const auto root = f.root();
  for (const char* obj : {"dem", "cg/z", "cg/rho_l", "cg/stress_se", "cg/beta_l", "fit/t", "fit/B",
                          "fit/B_kin", "fit/c", "fit/q", "fit/w_rel", "fit/h", "pde/phi",
                          "compare/phi_dem", "compare/phi_pde", "compare/l1", "compare/com_dem"}) {
    INFO(obj);
    CHECK(root.exists(obj));
  }
  CHECK(root.open_group("compare").attr_string("verdict") == (r.status == 0 ? "pass" : "fail"));
  // large particles rise: their centre of mass goes up and they move up relative to the bulk
  const auto com = root.read_double("compare/com_dem");
  REQUIRE(com.size() >= 3);
  CHECK(com.back() > com.front());
  const auto w_rel = root.read_double("fit/w_rel");
  double mean = 0;
  for (double w : w_rel) mean += w / w_rel.size();
  CHECK(mean > 0);
  const auto fit = root.open_group("fit");
  CHECK(std::isfinite(fit.attr_double("q_eq9")));
  CHECK(fit.attr_double("q_com") > 0);
  const fs::path report = dir / "quick_report";
  CHECK(fs::exists(report / "summary.md"));
  CHECK(fs::exists(report / "phi_history.png"));
  CHECK(fs::exists(report / "fig2_stress_fraction.png"));
  CHECK(r.output.find("Verdict") != std::string::npos);  // the summary goes to stdout even with -q
  fs::remove_all(dir);
}

TEST_CASE("an interrupted run resumed from its checkpoint matches an uninterrupted one", "[slow][pipeline]") {
  const fs::path dir = scratch("resume");
  const std::string opts = " --set dem.t_end=80 --set cg.steady_window=[60,80] "
                           "--set cg.windows.length=5 --set cg.windows.stop=75 "
                           "--set output.frames_interval=10 --set output.contacts=true -q";
  const std::string a = (dir / "a.h5").string(), b = (dir / "b.h5").string();
  const auto ra = run_sift("run " + case_path("quick.toml") + " -o " + a + opts);
  INFO(ra.output);
  REQUIRE(fs::exists(a));
  // b: started in the background, interrupted with SIGINT, then resumed
  const std::string cmd = std::string("CI=true ") + SIFT_EXE + " run " + case_path("quick.toml") +
                          " -o " + b + opts + " > /dev/null 2>&1 & echo $!";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  int pid = 0;
  REQUIRE(fscanf(p, "%d", &pid) == 1);
  pclose(p);
  std::this_thread::sleep_for(std::chrono::seconds(4));
  ::kill(pid, SIGINT);
  for (int i = 0; i < 100 && ::kill(pid, 0) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const bool interrupted = !fs::exists(b);
  if (interrupted) {
    CHECK(fs::exists(b + ".partial"));
    CHECK(fs::exists(dir / "b.ckpt.h5"));
    const auto rb = run_sift("run " + case_path("quick.toml") + " -o " + b + opts + " --resume");
    INFO(rb.output);
  }
  REQUIRE(fs::exists(b));
  sift::h5::File fa(a, sift::h5::File::Mode::read_only), fb(b, sift::h5::File::Mode::read_only);
  for (const char* obj : {"cg/rho_l", "cg/stress", "cg/beta_l", "cg/velocity_l", "fit/B",
                          "dem/frames/000007/position", "dem/frames/000007/velocity"}) {
    INFO(obj);
    CHECK(fa.root().read_double(obj) == fb.root().read_double(obj));  // bitwise
  }
  fs::remove_all(dir);
}
