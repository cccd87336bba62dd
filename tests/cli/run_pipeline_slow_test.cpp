// The whole pipeline on CI's quick case: every output exists, the large particles rise, the fits
// are finite, and an interrupted run resumed from its checkpoint ends bitwise where an
// uninterrupted one does.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <thread>
#include <unistd.h>

#include "cli/support/run_sift.hpp"
#include "sift/coupling/case/case_reader.hpp"
#include "sift/h5/h5.hpp"

namespace fs = std::filesystem;


TEST_CASE("sift run on the quick case writes every output and the large particles rise", "[slow][pipeline]") {
  const fs::path dir = scratch_dir("quick");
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
  {
    // The engine and what it did: a rebuild waits until some particle has moved skin/2 =
    // 0.1 d_s, about 1e-3 d_s per step at these speeds (u < 3, dt = 4e-4), so there are far
    // fewer rebuilds than steps; the rate is particles x steps over the wall time.
    const auto dem = root.open_group("dem");
    CHECK(dem.attr_string("engine") == "sift");
    const double steps = 300.0 / dem.attr_double("dt");
    const auto rebuilds = dem.attr_int64("neighbor_rebuilds");
    CHECK(rebuilds > 1);
    CHECK(rebuilds < steps / 10);
    const double n = dem.attr_double("n_small") + dem.attr_double("n_large") + dem.attr_double("n_base");
    CHECK(dem.attr_double("particle_steps_per_s") ==
          Approx(n * steps / dem.attr_double("wall_s")).epsilon(1e-6));
  }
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
  // Steady window: the time-averaged sigma_zz is lithostatic, int_z^inf rho g cos(theta) dz',
  // within its standard error at every node, down through the base (extended stress).
  {
    sift::h5::Dims dims;
    const auto steady = root.read_double("cg/steady");
    const std::size_t k = steady.size() - 1;
    REQUIRE(steady[k] == 1.0);
    const auto z = root.read_double("cg/z");
    const auto rho = root.read_double("cg/rho", &dims);
    const auto stress = root.read_double("cg/stress");
    const auto stress_se = root.read_double("cg/stress_se");
    const std::size_t nz = z.size();
    const double g_cos = std::cos(24.0 * M_PI / 180.0);  // quick.toml's angle
    std::vector<double> P(nz, 0.0);
    for (std::size_t i = nz - 1; i-- > 0;)
      P[i] = P[i + 1] + 0.5 * (rho[k * nz + i] + rho[k * nz + i + 1]) * (z[i + 1] - z[i]) * g_cos;
    int checked = 0;
    for (std::size_t i = 0; i < nz; ++i) {
      const double s = stress[(k * nz + i) * 9 + 8], se = stress_se[(k * nz + i) * 9 + 8];
      INFO("z = " << z[i] << ": sigma_zz " << s << ", lithostatic " << P[i] << ", se " << se);
      CHECK(std::abs(s - P[i]) <= 3 * se + 1e-3 * P[0]);
      checked += P[i] > 0.5 * P[0];
    }
    CHECK(z.front() < 0);  // the profile reaches below the base, where sigma_zz = weight / A
    CHECK(checked > 20);
  }
  const fs::path report = dir / "quick_report";
  CHECK(fs::exists(report / "summary.md"));
  CHECK(fs::exists(report / "phi_history.png"));
  CHECK(fs::exists(report / "fig2_stress_fraction.png"));
  CHECK(r.output.find("Verdict") != std::string::npos);  // the summary goes to stdout even with -q
  fs::remove_all(dir);
}

TEST_CASE("sift cg on stored frames reproduces the run's own coarse-graining", "[slow][pipeline]") {
  const fs::path dir = scratch_dir("recg");
  // Frames at every coarse-graining sample, so that both see the same samples.
  const std::string opts = " --set dem.t_end=12 --set cg.steady_window=[8,12] "
                           "--set cg.windows.length=2 --set cg.windows.stop=10 "
                           "--set output.frames_interval=0.1 --set output.contacts=true -q";
  const std::string run = (dir / "run.h5").string(), again = (dir / "again.h5").string();
  const auto r = run_sift("run " + case_path("quick.toml") + " -o " + run + opts);
  INFO(r.output);
  REQUIRE(fs::exists(run));
  CHECK(fs::exists(dir / "run.xdmf"));
  const auto rc = run_sift("cg " + run + " -o " + again);
  INFO(rc.output);
  REQUIRE(rc.status == 0);
  sift::h5::File fa(run, sift::h5::File::Mode::read_only), fb(again, sift::h5::File::Mode::read_only);
  CHECK(fa.root().read_double("cg/samples") == fb.root().read_double("cg/samples"));
  for (const char* obj : {"cg/rho_l", "cg/velocity_s", "cg/stress", "cg/contact_stress_l", "cg/beta_l",
                          "cg/kinetic_stress_s"}) {
    INFO(obj);
    const auto a = fa.root().read_double(obj), b = fb.root().read_double(obj);
    REQUIRE(a.size() == b.size());
    double scale = 0, diff = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      scale = std::max(scale, std::abs(a[i]));
      diff = std::max(diff, std::abs(a[i] - b[i]));
    }
    CHECK(diff <= 1e-12 * scale);
  }
  // another kernel from the same frames, without rerunning the DEM
  const auto rg = run_sift("cg " + run + " -o " + (dir / "gauss.h5").string() + " --set cg.kernel=gauss");
  CHECK(rg.status == 0);
  const auto bad = run_sift("cg " + run + " -o " + (dir / "x.h5").string() + " --set dem.angle=20");
  CHECK(bad.status == 2);
  fs::remove_all(dir);
}

namespace {
// `sift run ARGS` started in the background and sent SIGINT once its first checkpoint exists,
// i.e. inside the DEM loop; returns when it has exited.
void interrupt_run(const std::string& args, const fs::path& ckpt) {
  const std::string cmd = std::string("CI=true ") + SIFT_EXE + " run " + args +
                          " > /dev/null 2>&1 & echo $!";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  int pid = 0;
  REQUIRE(fscanf(p, "%d", &pid) == 1);
  pclose(p);
  for (int i = 0; i < 600 && !fs::exists(ckpt); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(pid, SIGINT);
  for (int i = 0; i < 100 && ::kill(pid, 0) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
}
}  // namespace

TEST_CASE("an interrupted run resumed from its checkpoint matches an uninterrupted one", "[slow][pipeline]") {
  const fs::path dir = scratch_dir("resume");
  const std::string opts = " --set dem.t_end=160 --set cg.steady_window=[120,160] "
                           "--set cg.windows.length=10 --set cg.windows.stop=150 "
                           "--set output.frames_interval=20 --set output.contacts=true "
                           "--set output.checkpoint_interval=0.5 -q";
  const std::string a = (dir / "a.h5").string(), b = (dir / "b.h5").string();
  const auto ra = run_sift("run " + case_path("quick.toml") + " -o " + a + opts);
  INFO(ra.output);
  REQUIRE(fs::exists(a));
  // b: started in the background, interrupted with SIGINT, then resumed
  const fs::path ckpt = dir / "b.ckpt.h5";
  interrupt_run(case_path("quick.toml") + " -o " + b + opts, ckpt);
  REQUIRE_FALSE(fs::exists(b));  // interrupted: no complete file under the final name
  CHECK(fs::exists(b + ".partial"));
  CHECK(fs::exists(ckpt));
  double wall_interrupted = 0;
  {
    sift::h5::File c(ckpt.string(), sift::h5::File::Mode::read_only);
    wall_interrupted = c.root().attr_double("dem_wall_s");
  }
  CHECK(wall_interrupted > 0);
  {
    // A checkpoint made before dem.lever_arm existed holds no line for it: it resumes as the
    // default (the bitwise checks below), and another value is a change of the case.
    sift::h5::File c(ckpt.string(), sift::h5::File::Mode::read_write);
    std::string stored = c.root().attr_string("case_toml");
    const std::string line = "lever_arm = \"contact\"\n";
    const std::size_t at = stored.find(line);
    REQUIRE(at != std::string::npos);
    stored.erase(at, line.size());
    // One made before 2026-12-17 holds pde.cells' default although the case did not give it
    // (format_case wrote every key): it resumes as not given.
    const std::size_t pde = stored.find("[pde]\n");
    REQUIRE(pde != std::string::npos);
    REQUIRE(stored.find("\ncells = ") == std::string::npos);
    stored.insert(pde + 6, "cells = 200\n");
    // One made before the 2026-12-17 afternoon: no marker line, [pde]'s q, diffusivity, depth and
    // [pde.initial] written as values (which sift run ignored then), and that day's [limits]
    // (max_profile_values 1e7, no max_pde_cell_steps). It resumes: limits are no parameters.
    const std::string marker = sift::coupling::case_text_marker;
    REQUIRE(stored.starts_with(marker));
    stored.erase(0, marker.size());
    auto replace_line = [&](const std::string& starts, const std::string& with) {
      const std::size_t b = stored.find("\n" + starts);
      REQUIRE(b != std::string::npos);
      const std::size_t e = stored.find('\n', b + 1);
      stored.replace(b + 1, e - b, with);
    };
    replace_line("# q: not given", "q = 1.0\n");
    replace_line("# diffusivity: not given", "diffusivity = 0.0\n");
    replace_line("# depth: not given", "depth = 1.0\n");
    replace_line("# kind: not given", "kind = \"uniform\"\n");
    replace_line("# phi_large: not given", "phi_large = 0.5\n");
    replace_line("max_pde_cell_steps = ", "");
    replace_line("max_profile_values = ", "max_profile_values = 10000000.0\n");
    c.root().set_attr("case_toml", stored);
  }
  const auto changed = run_sift("run " + case_path("quick.toml") + " -o " + b + opts +
                                " --set 'dem.lever_arm=\"lammps\"' --resume");
  INFO(changed.output);
  CHECK(changed.status == 2);
  CHECK(changed.output.find("dem.lever_arm") != std::string::npos);
  {
    // One made before dem.adaptive_skin existed ran with a fixed skin, which is not the default:
    // refused, with the --set that resumes it.
    const std::string line = "adaptive_skin = true\n";
    auto edit = [&](bool remove) {
      sift::h5::File c(ckpt.string(), sift::h5::File::Mode::read_write);
      std::string stored = c.root().attr_string("case_toml");
      if (remove) {
        const std::size_t at = stored.find(line);
        REQUIRE(at != std::string::npos);
        stored.erase(at, line.size());
      } else {
        const std::size_t at = stored.find("\nbase_coverage = ");
        REQUIRE(at != std::string::npos);
        stored.insert(at + 1, line);
      }
      c.root().set_attr("case_toml", stored);
    };
    edit(true);
    const auto old = run_sift("run " + case_path("quick.toml") + " -o " + b + opts + " --resume");
    INFO(old.output);
    CHECK(old.status == 2);
    CHECK(old.output.find("--set dem.adaptive_skin=false") != std::string::npos);
    edit(false);
  }
  const auto rb = run_sift("run " + case_path("quick.toml") + " -o " + b + opts + " --resume");
  INFO(rb.output);
  REQUIRE(fs::exists(b));
  sift::h5::File fa(a, sift::h5::File::Mode::read_only), fb(b, sift::h5::File::Mode::read_only);
  {
    // The record of the resumed run covers both segments: its wall time includes the
    // interrupted one, and its rate counts every step.
    const auto d = fb.root().open_group("dem");
    const double wall = d.attr_double("wall_s");
    CHECK(wall > wall_interrupted);
    const double particles = static_cast<double>(d.attr_int64("n_small") + d.attr_int64("n_large") +
                                                 d.attr_int64("n_base"));
    const double steps = d.attr_double("particle_steps_per_s") * wall / particles;
    CHECK(steps == Approx(160.0 / d.attr_double("dt")).epsilon(1e-6));
  }
  // The overlap record too: the interval the interruption fell in keeps its peak from before
  // the checkpoint.
  for (const char* obj : {"cg/rho_l", "cg/stress", "cg/beta_l", "cg/velocity_l", "fit/B",
                          "dem/frames/000007/position", "dem/frames/000007/velocity",
                          "dem/max_overlap", "dem/window_max_overlap"}) {
    INFO(obj);
    CHECK(fa.root().read_double(obj) == fb.root().read_double(obj));  // bitwise
  }
  fs::remove_all(dir);
}

TEST_CASE("a checkpoint from before sift run honoured [pde] resumes a case that gives pde.q, and "
          "the resumed analysis honours it", "[slow][pipeline]") {
  const fs::path dir = scratch_dir("resume_pde_q");
  // The quick case as it is (a steady flow by t = 300, so there is a comparison).
  const std::string opts = " --set output.checkpoint_interval=0.5 --set pde.q=0.05 -q";
  const std::string b = (dir / "b.h5").string();
  const fs::path ckpt = dir / "b.ckpt.h5";
  interrupt_run(case_path("quick.toml") + " -o " + b + opts, ckpt);
  REQUIRE(fs::exists(ckpt));
  {
    // The stored text as format_case wrote it before: no marker, q written as a value.
    sift::h5::File c(ckpt.string(), sift::h5::File::Mode::read_write);
    std::string stored = c.root().attr_string("case_toml");
    const std::string marker = sift::coupling::case_text_marker;
    REQUIRE(stored.starts_with(marker));
    stored.erase(0, marker.size());
    REQUIRE(stored.find("\nq = 0.05\n") != std::string::npos);
    c.root().set_attr("case_toml", stored);
  }
  const auto r = run_sift("run " + case_path("quick.toml") + " -o " + b + opts + " --resume");
  INFO(r.output);
  CHECK(r.status != 2);  // resumed (the verdict with q = 0.05 may pass or fail)
  REQUIRE(fs::exists(b));
  sift::h5::File f(b, sift::h5::File::Mode::read_only);
  const auto cmp = f.root().open_group("compare");
  CHECK(cmp.attr_string("q_route") == "case");
  CHECK(cmp.attr_double("q") == Approx(0.05));
  fs::remove_all(dir);
}
