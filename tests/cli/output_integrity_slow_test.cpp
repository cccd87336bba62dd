// Run files and checkpoints survive what happens to real runs: a second writer started against a
// live run, a run killed outright, an interrupted run started again by mistake (or with another
// case, or without its .partial), and a disk that fills up (a file-size limit, as `ulimit -f`).
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <thread>

#include "cli/support/run_sift.hpp"
#include "sift/h5/h5.hpp"

namespace fs = std::filesystem;

namespace {

// A run of a few seconds (quick.toml to t = 30, about 1.5 s of DEM on one core with the engine
// of 2026-12-18) and a longer one (t = 60). The tests signal a run at its first checkpoint
// (0.3 s of wall time in): it must still be running then, so a faster engine needs longer runs
// (at t = 10 the run had finished before the signal).
const std::string short_run = " --set dem.t_end=30 --set cg.steady_window=[26,30] "
                              "--set cg.windows.length=2 --set cg.windows.stop=28 -q";
const std::string long_run = " --set dem.t_end=60 --set cg.steady_window=[56,60] "
                             "--set cg.windows.length=2 --set cg.windows.stop=56 -q";

// `sift ARGS` in the background; its PID.
int start_sift(const std::string& args) {
  const std::string cmd = std::string("CI=true exec ") + SIFT_EXE + " " + args +
                          " > /dev/null 2>&1 & echo $!";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return 0;
  int pid = 0;
  if (fscanf(p, "%d", &pid) != 1) pid = 0;
  pclose(p);
  return pid;
}

bool wait_for(const fs::path& p, int seconds = 60) {
  for (int i = 0; i < seconds * 20 && !fs::exists(p); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  return fs::exists(p);
}

void wait_exit(int pid, int seconds = 120) {
  for (int i = 0; i < seconds * 10 && ::kill(pid, 0) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
}

// sift ARGS under a file-size limit of `kib` KiB (what `ulimit -f` sets), SIGXFSZ left at its
// default (killing) action: sift itself must turn the limit into a write error.
SiftResult run_sift_limited(long kib, const std::string& args) {
  return run_command("/bin/bash -c 'trap - XFSZ; ulimit -f " + std::to_string(kib) +
                     "; CI=true exec " + SIFT_EXE + " " + args + "' 2>&1");
}


// A whole, readable run file: root attributes, the DEM's and the comparison's groups.
void check_complete_run_file(const std::string& path) {
  INFO(path);
  REQUIRE(fs::exists(path));
  sift::h5::File f(path, sift::h5::File::Mode::read_only);
  const auto root = f.root();
  CHECK(root.has_attr("case_toml"));
  CHECK(root.has_attr("created"));
  CHECK(root.exists("dem"));
  CHECK(root.exists("cg/rho_l"));
  CHECK(root.exists("compare"));
}

// An interrupted run of `opts` into dir/run.h5: SIGINT once its first checkpoint exists.
void interrupted_run(const fs::path& dir, const std::string& opts) {
  const std::string out = (dir / "run.h5").string();
  const int pid = start_sift("run " + case_path("quick.toml") + " -o " + out + opts);
  REQUIRE(pid > 0);
  REQUIRE(wait_for(dir / "run.ckpt.h5"));
  ::kill(pid, SIGINT);
  wait_exit(pid);
  REQUIRE_FALSE(fs::exists(out));
  REQUIRE(fs::exists(out + ".partial"));
  REQUIRE(fs::exists(dir / "run.ckpt.h5"));
}

}  // namespace

TEST_CASE("a second writer of a live run's output is refused and the first run's file stays whole",
          "[slow][output]") {
  const fs::path dir = scratch_dir("two_writers");
  const std::string out = (dir / "c.h5").string();
  const int first = start_sift("run " + case_path("quick.toml") + " -o " + out + long_run);
  REQUIRE(first > 0);
  REQUIRE(wait_for(out + ".partial"));
  // Until its header is on disk (the first flush, after the scene is set up): what a truncation
  // would destroy for good, as the first run writes it only once.
  std::error_code ec;
  for (int i = 0; i < 1200 && fs::file_size(out + ".partial", ec) < 4000; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  REQUIRE(fs::file_size(out + ".partial") >= 4000);
  REQUIRE(::kill(first, 0) == 0);  // still running
  for (const char* flags : {"", " --force", " --resume", " --force --resume"}) {
    const auto second = run_sift("run " + case_path("quick.toml") + " -o " + out + long_run + flags);
    INFO(flags << ": " << second.output);
    CHECK(second.status == 2);
    CHECK(has(second.output, out + ": is being written by another sift process (PID " +
                                 std::to_string(first) + ","));
  }
  // A sift pde or sift cg into the same file is refused the same way.
  const auto pde = run_sift("pde " + case_path("pde-homogeneous.toml") + " -o " + out + " --force -q");
  INFO(pde.output);
  CHECK(pde.status == 2);
  CHECK(has(pde.output, "is being written by another sift process"));
  wait_exit(first);
  check_complete_run_file(out);
  CHECK_FALSE(fs::exists(out + ".partial"));
  CHECK_FALSE(fs::exists(out + ".lock"));
  fs::remove_all(dir);
}

TEST_CASE("a run killed outright leaves no lock that blocks resuming it", "[slow][output]") {
  const fs::path dir = scratch_dir("killed");
  const std::string out = (dir / "run.h5").string();
  const int pid = start_sift("run " + case_path("quick.toml") + " -o " + out + short_run +
                             " --set output.checkpoint_interval=0.3");
  REQUIRE(pid > 0);
  REQUIRE(wait_for(dir / "run.ckpt.h5"));
  ::kill(pid, SIGKILL);
  wait_exit(pid);
  CHECK(fs::exists(out + ".lock"));  // left behind, but its lock died with the process
  const auto r = run_sift("run " + case_path("quick.toml") + " -o " + out + short_run +
                          " --set output.checkpoint_interval=0.3 --resume");
  INFO(r.output);
  CHECK((r.status == 0 || r.status == 1));
  check_complete_run_file(out);
  CHECK_FALSE(fs::exists(out + ".lock"));
  fs::remove_all(dir);
}

TEST_CASE("an interrupted run is not started over by mistake, nor resumed into another case",
          "[slow][output]") {
  const fs::path dir = scratch_dir("restart");
  const std::string out = (dir / "run.h5").string();
  const std::string opts = short_run + " --set output.checkpoint_interval=0.3";
  interrupted_run(dir, opts);
  const std::string partial = slurp(out + ".partial"), ckpt = slurp(dir / "run.ckpt.h5");
  const std::string run = "run " + case_path("quick.toml") + " -o " + out;

  // again without --resume or --force: refused, both files as they were
  auto r = run_sift(run + opts);
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(has(r.output, out + ".partial"));
  CHECK(has(r.output, (dir / "run.ckpt.h5").string()));
  CHECK(has(r.output, "--resume"));
  CHECK(has(r.output, "--force"));
  CHECK(slurp(out + ".partial") == partial);
  CHECK(slurp(dir / "run.ckpt.h5") == ckpt);

  // --resume with another case: refused naming the key and both values
  r = run_sift(run + opts + " --set dem.restitution=0.5 --resume");
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(has(r.output, "the case differs from the one the checkpoint"));
  CHECK(has(r.output, "dem.restitution = 0.5 (the checkpoint's case: 0.6)"));
  // ... also where the change alters the coarse-graining's accumulators (one window more): the
  // case is compared before they are read
  r = run_sift(run + " --set dem.t_end=10 --set cg.steady_window=[6,10] --set cg.windows.length=1 "
                     "--set cg.windows.stop=8 -q --set output.checkpoint_interval=0.3 --resume");
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(has(r.output, "cg.windows.length = 1.0 (the checkpoint's case: 2.0)"));

  // a sweep that finds this checkpoint as one of its runs', of another case: the run fails
  // naming the files to remove, not sift run's --force, which sweep does not have
  {
    const fs::path sweep_out = dir / "sweep";
    fs::create_directories(sweep_out);
    fs::copy_file(dir / "run.ckpt.h5", sweep_out / "000-restitution-0.5.ckpt.h5");
    fs::copy_file(out + ".partial", sweep_out / "000-restitution-0.5.h5.partial");
    std::ofstream(dir / "study.toml")
        << "base = \"" << case_path("quick.toml") << "\"\n[set]\n\"dem.t_end\" = 10\n"
        << "\"cg.steady_window\" = [6, 10]\n\"cg.windows.length\" = 2\n"
        << "\"cg.windows.stop\" = 8\n\"output.checkpoint_interval\" = 0.3\n"
        << "[axes]\n\"dem.restitution\" = [0.5]\n";
    r = run_sift("sweep " + (dir / "study.toml").string() + " -q -o " + sweep_out.string());
    INFO(r.output);
    CHECK(r.status == 3);
    const std::string log = slurp(sweep_out / "000-restitution-0.5.log");
    INFO(log);
    CHECK(has(log, "dem.restitution = 0.5 (the checkpoint's case: 0.6)"));
    CHECK(has(log, "removing " + (sweep_out / "000-restitution-0.5.ckpt.h5").string()));
    CHECK_FALSE(has(log, "--force instead"));
  }

  // --resume without the .partial: refused naming it
  fs::rename(out + ".partial", dir / "aside");
  r = run_sift(run + opts + " --resume");
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(has(r.output, out + ".partial: missing"));
  CHECK_FALSE(fs::exists(out));
  fs::rename(dir / "aside", out + ".partial");

  // and the run resumes as it should, on other thread counts too (no parameters of the run)
  CHECK(slurp(dir / "run.ckpt.h5") == ckpt);
  r = run_sift(run + opts + " --threads 2 --set cg.threads=2 --resume");
  INFO(r.output);
  CHECK((r.status == 0 || r.status == 1));
  check_complete_run_file(out);
  fs::remove_all(dir);
}

TEST_CASE("a resume never joins one run's .partial to another run's checkpoint", "[slow][output]") {
  const fs::path dir = scratch_dir("two_runs");
  const std::string opts = short_run + " --set output.checkpoint_interval=0.3";
  interrupted_run(dir, opts);  // run A: run.h5.partial and run.ckpt.h5
  // Run B, -o run (no .h5): its side files are run A's; --force starts it over, replacing the
  // checkpoint, and it is interrupted too.
  const int pid = start_sift("run " + case_path("quick.toml") + " -o " + (dir / "run").string() +
                             opts + " --set dem.seed=2 --force");
  REQUIRE(pid > 0);
  const auto before = fs::last_write_time(dir / "run.ckpt.h5");
  const auto replaced = [&] {
    std::error_code ec;
    const auto t = fs::last_write_time(dir / "run.ckpt.h5", ec);
    return !ec && t != before;
  };
  for (int i = 0; i < 1200 && !replaced(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  REQUIRE(replaced());
  ::kill(pid, SIGINT);
  wait_exit(pid);
  REQUIRE(fs::exists(dir / "run.h5.partial"));
  // Resuming A's file from B's checkpoint, with B's case (so the case check alone passes):
  // refused, and nothing committed (it used to give a run.h5 with A's frames and B's fields).
  const auto r = run_sift("run " + case_path("quick.toml") + " -o " + (dir / "run.h5").string() +
                          opts + " --set dem.seed=2 --resume");
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(has(r.output, "run.h5.partial: is not the run that checkpoint"));
  CHECK_FALSE(fs::exists(dir / "run.h5"));
  fs::remove_all(dir);
}

TEST_CASE("an interrupt during the analysis keeps the run .partial, and --resume redoes the "
          "analysis as the uninterrupted run did it", "[slow][output]") {
  const fs::path dir = scratch_dir("analysis_interrupt");
  // The only checkpoint is the DEM's last one, written just before the analysis starts; a fine
  // PDE grid makes the analysis take seconds, so that the signal lands inside it.
  const std::string opts = short_run + " --set output.checkpoint_interval=1000 --set pde.cells=3000";
  const std::string out = (dir / "run.h5").string(), whole = (dir / "whole.h5").string();
  const std::string log = (dir / "interrupted.log").string();
  // One shell starts sift, waits for that checkpoint, interrupts and reaps it: its exit status.
  const auto sh = run_command(
      "/bin/bash -c 'CI=true " + std::string(SIFT_EXE) + " run " + case_path("quick.toml") +
      " -o " + out + opts + " > " + log + " 2>&1 & pid=$!; for i in $(seq 1200); do [ -e " +
      (dir / "run.ckpt.h5").string() + " ] && break; sleep 0.05; done; sleep 0.2; " +
      "kill -INT $pid; wait $pid; echo status=$?'");
  const std::string said = slurp(log);
  INFO(sh.output);
  INFO(said);
  CHECK(has(sh.output, "status=3"));
  CHECK(has(said, "during the analysis"));
  CHECK(has(said, "continue with --resume (that redoes the analysis)"));
  CHECK_FALSE(fs::exists(out));  // not committed: nothing that looks complete
  CHECK(fs::exists(out + ".partial"));

  auto r = run_sift("run " + case_path("quick.toml") + " -o " + out + opts + " --resume");
  INFO(r.output);
  CHECK((r.status == 0 || r.status == 1));
  check_complete_run_file(out);
  r = run_sift("run " + case_path("quick.toml") + " -o " + whole + opts);
  CHECK((r.status == 0 || r.status == 1));
  sift::h5::File a(out, sift::h5::File::Mode::read_only), b(whole, sift::h5::File::Mode::read_only);
  for (const char* name : {"cg/phi_l", "fit/q", "fit/q_ls", "pde/phi", "compare/l1"}) {
    INFO(name);
    CHECK(a.root().read_double(name) == b.root().read_double(name));
  }
  fs::remove_all(dir);
}

TEST_CASE("a full disk stops the run at the failed write with exit 3, no crash, checkpoint intact",
          "[slow][output]") {
  const fs::path dir = scratch_dir("full_disk");
  const std::string out = (dir / "run.h5").string();
  const std::string run = "run " + case_path("quick.toml") + " -o " + out;

  SECTION("frames overflow the run file") {
    // Frames with contacts every 0.05: the .partial passes 2 MiB within the first few time units.
    const auto r = run_sift_limited(2048, run + short_run +
                                              " --set output.frames_interval=0.05 "
                                              "--set output.contacts=true");
    INFO(r.output);
    CHECK(r.status == 3);
    CHECK(has(r.output, out + ".partial: /dem/frames/"));
    CHECK(has(r.output, "File too large"));
    CHECK_FALSE(has(r.output, "Segmentation"));
    CHECK_FALSE(fs::exists(out));
    CHECK_FALSE(fs::exists(out + ".lock"));
    CHECK_FALSE(fs::exists(dir / "run.ckpt.h5.tmp"));
  }

  SECTION("a checkpoint that does not fit leaves the previous one as it was") {
    const std::string opts = short_run + " --set output.checkpoint_interval=0.3";
    interrupted_run(dir, opts);
    const std::string ckpt = slurp(dir / "run.ckpt.h5");
    // Half the checkpoint's size: the next checkpoint (no smaller) does not fit, the .partial
    // (header and scene only, no frames: ~8 KiB until the end) does.
    INFO("checkpoint of " << ckpt.size() << " bytes");
    REQUIRE(ckpt.size() > 256 * 1024);
    const long limit_kib = static_cast<long>(ckpt.size() / 2048);
    REQUIRE(fs::file_size(out + ".partial") < static_cast<std::uintmax_t>(limit_kib) * 1024);
    const auto r = run_sift_limited(limit_kib, run + opts + " --resume");
    INFO(r.output);
    CHECK(r.status == 3);
    CHECK(has(r.output, (dir / "run.ckpt.h5.tmp").string() + ": "));
    CHECK(has(r.output, "File too large"));
    CHECK_FALSE(fs::exists(dir / "run.ckpt.h5.tmp"));
    CHECK(slurp(dir / "run.ckpt.h5") == ckpt);
    // with room again, the run resumes from that checkpoint and completes
    const auto again = run_sift(run + opts + " --resume");
    INFO(again.output);
    CHECK((again.status == 0 || again.status == 1));
    check_complete_run_file(out);
  }
  fs::remove_all(dir);
}
