// `sift sweep` end to end on tiny chutes: two MPI ranks sharing the runs dynamically, the summary
// against the run files it summarises, resume after an interruption, and one failing run that
// does not stop the others.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <set>
#include <thread>

#include "cli/support/run_sift.hpp"
#include "sift/h5/h5.hpp"

namespace fs = std::filesystem;

namespace {

// quick.toml cut down to a few seconds of simulated flow: enough for every stage to run.
std::string write_sweep(const fs::path& dir, double t_end, const std::string& axes,
                        const std::string& extra_set = "") {
  const fs::path p = dir / "tiny.toml";
  std::ofstream(p) << "base = \"" << case_path("quick.toml") << "\"\n"
                   << "[set]\n"
                   << "\"dem.t_end\" = " << t_end << "\n"
                   << "\"cg.steady_window\" = [" << 0.6 * t_end << ", " << t_end << "]\n"
                   << "\"cg.windows.length\" = " << 0.2 * t_end << "\n"
                   << "\"cg.windows.stop\" = " << 0.8 * t_end << "\n"
                   << "\"output.checkpoint_interval\" = 0.5\n"
                   << extra_set << "[axes]\n"
                   << axes;
  return p.string();
}

// Equal, or both absent (NaN: a 12-unit run may have too few windows for some routes).
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

std::vector<double> column(const sift::h5::Group& root, const std::string& name) {
  return root.read_double(name);
}

}  // namespace

TEST_CASE("mpirun -n 2 sift sweep shares the runs between ranks and summarises them", "[slow][sweep]") {
  const fs::path dir = scratch_dir("sweep_mpi");
  const fs::path out = dir / "out";
  const std::string sweep =
      write_sweep(dir, 12, "\"dem.size_ratio\" = [1.5, 2.0]\n\"dem.seed\" = [1, 2]\n");
  const std::string cmd = std::string("CI=true ") + SIFT_MPIEXEC +
                          " --allow-run-as-root --oversubscribe -n 2 " + SIFT_EXE + " sweep " +
                          sweep + " -o " + out.string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::string output;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) output.append(buf, n);
  const int st = pclose(p);
  INFO(output);
  REQUIRE(WIFEXITED(st));
  CHECK((WEXITSTATUS(st) == 0 || WEXITSTATUS(st) == 1));  // verdicts of 12-unit runs may fail
  REQUIRE(fs::exists(out / "summary.h5"));
  CHECK(fs::exists(out / "summary.md"));

  sift::h5::File f((out / "summary.h5").string(), sift::h5::File::Mode::read_only);
  const auto root = f.root();
  CHECK(root.attr_int64("runs") == 4);
  CHECK(root.attr_int64("failed") == 0);
  const auto ok = root.read_int64("table/ok"), rank = root.read_int64("table/rank");
  CHECK(ok == std::vector<std::int64_t>{1, 1, 1, 1});
  // dynamic hand-out: each rank ran at least one of the four
  CHECK(std::set<std::int64_t>(rank.begin(), rank.end()) == std::set<std::int64_t>{0, 1});

  const auto ratio = column(root, "table/dem.size_ratio"), seed = column(root, "table/dem.seed");
  CHECK(ratio == std::vector<double>{1.5, 1.5, 2.0, 2.0});
  CHECK(seed == std::vector<double>{1, 2, 1, 2});
  const auto B = column(root, "table/B"), q = column(root, "table/q_pde_fit");
  const char* names[] = {"000-size_ratio-1.5-seed-1", "001-size_ratio-1.5-seed-2",
                         "002-size_ratio-2.0-seed-1", "003-size_ratio-2.0-seed-2"};
  for (int k = 0; k < 4; ++k) {
    INFO(names[k]);
    const fs::path run = out / (std::string(names[k]) + ".h5");
    REQUIRE(fs::exists(run));
    sift::h5::File rf(run.string(), sift::h5::File::Mode::read_only);
    // the summary holds what the run file holds
    CHECK(same(B[k], rf.root().open_group("fit/steady").attr_double("B")));
    CHECK(same(q[k], rf.root().open_group("fit").attr_double("q_pde_fit")));
    // equal volumes by default: n_large = n_small / r^3
    const auto dem = rf.root().open_group("dem");
    CHECK(dem.attr_int64("n_large") == std::lround(300.0 / std::pow(ratio[k], 3)));
  }
  // groups: the mean and spread over the two seeds, computed here independently
  const auto g_ratio = column(root, "groups/dem.size_ratio");
  const auto g_mean = column(root, "groups/B_mean"), g_std = column(root, "groups/B_std");
  REQUIRE(g_ratio == std::vector<double>{1.5, 2.0});
  for (int j = 0; j < 2; ++j) {
    const double a = B[2 * j], b = B[2 * j + 1];
    CHECK(g_mean[j] == Approx(0.5 * (a + b)).epsilon(1e-12));
    CHECK(g_std[j] == Approx(std::abs(a - b) / std::sqrt(2.0)).epsilon(1e-9));
  }
  fs::remove_all(dir);
}

TEST_CASE("mpirun -n 2 sift sweep of LAMMPS runs is refused before any run", "[slow][sweep]") {
  // Each run's lmp died in MPI_Init inside the rank, and the sweep then hung.
  const fs::path dir = scratch_dir("sweep_mpi_lammps");
  const std::string sweep = write_sweep(dir, 12, "\"dem.seed\" = [1, 2]\n", "\"dem.engine\" = \"lammps\"\n");
  const auto r = run_command(std::string("CI=true timeout 60 ") + SIFT_MPIEXEC +
                             " --allow-run-as-root --oversubscribe -n 2 " + SIFT_EXE + " sweep " +
                             sweep + " -o " + (dir / "out").string() + " 2>&1");
  INFO(r.output);
  CHECK(r.status != 0);
  CHECK(r.status != 124);  // not a hang
  CHECK(has(r.output, "key 'dem.engine' = \"lammps\": run 000-seed-1 uses LAMMPS"));
  CHECK_FALSE(fs::exists(dir / "out" / "000-seed-1.h5.partial"));
  fs::remove_all(dir);
}

TEST_CASE("a sweep interrupted midway skips complete runs and resumes the unfinished one", "[slow][sweep]") {
  const fs::path dir = scratch_dir("sweep_resume");
  const fs::path out = dir / "out";
  const std::string sweep = write_sweep(dir, 40, "\"dem.seed\" = [1, 2, 3]\n");
  const std::string args = " sweep " + sweep + " -q -o " + out.string();
  // Started in the background (exec: the pid is sift's own), interrupted with SIGINT once the
  // first run is complete and the second has written a checkpoint.
  FILE* p = popen(("exec " + std::string(SIFT_EXE) + args + " > /dev/null 2>&1 & echo $!").c_str(), "r");
  REQUIRE(p);
  int pid = 0;
  REQUIRE(fscanf(p, "%d", &pid) == 1);
  pclose(p);
  const fs::path first = out / "000-seed-1.h5", second_ckpt = out / "001-seed-2.ckpt.h5";
  for (int i = 0; i < 1200 && !(fs::exists(first) && fs::exists(second_ckpt)); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  REQUIRE(fs::exists(first));
  REQUIRE(fs::exists(second_ckpt));
  ::kill(pid, SIGINT);
  for (int i = 0; i < 200 && ::kill(pid, 0) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  CHECK_FALSE(fs::exists(out / "001-seed-2.h5"));
  CHECK(fs::exists(out / "001-seed-2.h5.partial"));
  CHECK_FALSE(fs::exists(out / "002-seed-3.h5.partial"));  // the hand-out stopped
  CHECK_FALSE(fs::exists(out / "summary.h5"));
  const auto first_time = fs::last_write_time(first);

  const auto r = run_sift(args);
  INFO(r.output);
  CHECK((r.status == 0 || r.status == 1));
  CHECK(fs::last_write_time(first) == first_time);  // not run again
  sift::h5::File f((out / "summary.h5").string(), sift::h5::File::Mode::read_only);
  const auto runs = f.root().open_group("runs");
  CHECK(runs.open_group("000-seed-1").attr_string("status") == "skipped");
  CHECK(runs.open_group("001-seed-2").attr_string("status") == "done");
  CHECK(runs.open_group("001-seed-2").attr_int64("resumed") == 1);
  CHECK(runs.open_group("002-seed-3").attr_string("status") == "done");
  CHECK(runs.open_group("002-seed-3").attr_int64("resumed") == 0);
  CHECK(f.root().attr_int64("failed") == 0);
  fs::remove_all(dir);
}

TEST_CASE("a run that blows up is recorded with its error and the others complete", "[slow][sweep]") {
  const fs::path dir = scratch_dir("sweep_fail");
  const fs::path out = dir / "out";
  // dt = t_c is far beyond the explicit integrator's stability limit (dt < t_c / pi... ): the
  // failure detector stops that run; the schema accepts it because large steps are allowed here.
  const std::string sweep = write_sweep(dir, 12, "\"dem.time_step\" = [\"tc/50\", \"tc/1\"]\n",
                                        "\"dem.allow_large_time_step\" = true\n");
  const auto r = run_sift("sweep " + sweep + " -q -o " + out.string());
  INFO(r.output);
  CHECK(r.status == 3);
  CHECK(r.output.find("1 failed") != std::string::npos);
  CHECK(r.output.find("blow-up") != std::string::npos);  // why, in the table's failure list
  sift::h5::File f((out / "summary.h5").string(), sift::h5::File::Mode::read_only);
  CHECK(f.root().attr_int64("failed") == 1);
  CHECK(f.root().read_int64("table/ok") == std::vector<std::int64_t>{1, 0});
  const auto bad = f.root().open_group("runs/001-time_step-tc_1");
  CHECK(bad.attr_string("status") == "failed");
  CHECK(bad.attr_string("message").find("blow-up") != std::string::npos);
  CHECK(fs::exists(out / "000-time_step-tc_50.h5"));
  fs::remove_all(dir);
}
