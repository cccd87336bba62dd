// Output paths are checked before any work starts (a directory for -o, a file for --report, a
// file for sift sweep -o): exit 2 at once naming the path, never after the whole run. Leftovers
// of an interrupted run are never silently replaced. The output lock, and the case diff of a
// refused resume. (Concurrent runs, interrupted runs and a full disk: output_integrity_slow_test.)
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "cli/support/run_sift.hpp"
#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/io/checkpoint.hpp"
#include "sift/coupling/io/output_lock.hpp"
#include "sift/error.hpp"
#include "sift/h5/h5.hpp"

namespace fs = std::filesystem;

TEST_CASE("an output path that is a directory is refused before any work", "[cli][output]") {
  const fs::path dir = scratch_dir("out_is_dir");
  const fs::path target = dir / "target";
  fs::create_directories(target);
  SECTION("sift run -o DIR --force") {
    const auto r = run_sift_within(60, "run " + case_path("quick.toml") + " -o " + target.string() +
                                      " --force -q");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(has(r.output, target.string() + ": -o names a directory"));
  }
  SECTION("sift pde -o DIR --force") {
    const auto r = run_sift_within(60, "pde " + case_path("pde-homogeneous.toml") + " -o " +
                                      target.string() + " --force -q");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(has(r.output, target.string() + ": the output names a directory"));
    CHECK_FALSE(fs::exists(target.string() + ".partial"));
  }
  SECTION("sift cg RUN -o DIR --force: before the input is even read") {
    const fs::path in = dir / "in.h5";
    { sift::h5::File f(in.string(), sift::h5::File::Mode::create_truncate); }
    const auto r = run_sift_within(60, "cg " + in.string() + " -o " + target.string() + " --force -q");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(has(r.output, target.string() + ": -o names a directory"));
  }
  SECTION("sift cg RUN -o EXISTING without --force: before the input is read") {
    const fs::path in = dir / "in.h5", existing = dir / "existing.h5";
    { sift::h5::File f(in.string(), sift::h5::File::Mode::create_truncate); }
    std::ofstream(existing) << "x";
    const auto r = run_sift_within(60, "cg " + in.string() + " -o " + existing.string() + " -q");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(has(r.output, existing.string() + ": exists; pass --force"));
  }
  fs::remove_all(dir);
}

TEST_CASE("sift run --report naming an existing file is refused before the DEM starts", "[cli][output]") {
  const fs::path dir = scratch_dir("report_is_file");
  const fs::path report = dir / "report", out = dir / "out.h5";
  std::ofstream(report) << "not a folder\n";
  const auto r = run_sift_within(60, "run " + case_path("quick.toml") + " -o " + out.string() +
                                    " --report " + report.string() + " -q");
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(has(r.output, report.string() + ": --report names an existing file"));
  CHECK_FALSE(fs::exists(out.string() + ".partial"));  // nothing started
  CHECK(slurp(report) == "not a folder\n");
  fs::remove_all(dir);
}

TEST_CASE("sift sweep -o naming a file is refused with exit 2 before any run", "[cli][output][sweep]") {
  const fs::path dir = scratch_dir("sweep_out_file");
  const fs::path sweep = dir / "study.toml", out = dir / "out";
  std::ofstream(sweep) << "base = \"" << case_path("quick.toml") << "\"\n[axes]\n\"dem.seed\" = [1, 2]\n";
  std::ofstream(out) << "a file\n";
  const auto r = run_sift_within(60, "sweep " + sweep.string() + " -o " + out.string() + " -q");
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(has(r.output, out.string() + ": -o names an existing file"));
  fs::remove_all(dir);
}

TEST_CASE("the leftovers of an interrupted run are not replaced without --resume or --force",
          "[cli][output]") {
  const fs::path dir = scratch_dir("leftovers");
  const std::string out = (dir / "run.h5").string();
  std::ofstream(out + ".partial") << "partial bytes";
  std::ofstream(dir / "run.ckpt.h5") << "checkpoint bytes";
  const auto r = run_sift_within(60, "run " + case_path("quick.toml") + " -o " + out + " -q");
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(has(r.output, out + ".partial"));
  CHECK(has(r.output, (dir / "run.ckpt.h5").string()));
  CHECK(has(r.output, "--resume"));
  CHECK(has(r.output, "--force"));
  CHECK(slurp(out + ".partial") == "partial bytes");
  CHECK(slurp(dir / "run.ckpt.h5") == "checkpoint bytes");
  CHECK_FALSE(fs::exists(out + ".lock"));
  fs::remove_all(dir);
}

TEST_CASE("sift run --resume without the interrupted run's .partial is refused naming it", "[cli][output]") {
  const fs::path dir = scratch_dir("resume_no_partial");
  const std::string out = (dir / "run.h5").string();
  std::ofstream(dir / "run.ckpt.h5") << "checkpoint bytes";
  const auto r = run_sift_within(60, "run " + case_path("quick.toml") + " -o " + out + " --resume -q");
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(has(r.output, out + ".partial: missing"));
  CHECK_FALSE(fs::exists(out));
  CHECK(slurp(dir / "run.ckpt.h5") == "checkpoint bytes");
  fs::remove_all(dir);
}

TEST_CASE("an output lock held elsewhere refuses a second writer naming the holder's PID",
          "[output][lock]") {
  using sift::coupling::OutputLock;
  const fs::path dir = scratch_dir("lock");
  const std::string out = (dir / "run.h5").string();
  {
    OutputLock a(out);
    REQUIRE(a.held());
    CHECK(fs::exists(out + ".lock"));
    // flock locks belong to the open file, so a second lock in this process conflicts too
    try {
      OutputLock b(out);
      FAIL("a second lock was granted");
    } catch (const sift::IoError& e) {
      CHECK(has(e.what(), out + ": is being written by another sift process"));
      CHECK(has(e.what(), "PID " + std::to_string(::getpid())));
    }
  }
  CHECK_FALSE(fs::exists(out + ".lock"));  // released: removed
  // A lock file left by a process that died (its lock died with it) does not block.
  std::ofstream(out + ".lock") << "999999\n";
  {
    OutputLock c(out);
    CHECK(c.held());
    CHECK(slurp(out + ".lock") == std::to_string(::getpid()) + "\n");
  }
  // A lock held by another process.
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t child = ::fork();
  if (child == 0) {
    try {
      OutputLock held(out);
      char c = 'x';
      (void)!::write(ready[1], &c, 1);
      ::pause();
    } catch (...) {
    }
    ::_exit(0);
  }
  char c;
  REQUIRE(::read(ready[0], &c, 1) == 1);
  CHECK_THROWS_WITH(OutputLock(out), Catch::Contains("PID " + std::to_string(child)));
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  CHECK_NOTHROW(OutputLock(out));  // the holder died: free again
  ::close(ready[0]);
  ::close(ready[1]);
  fs::remove_all(dir);
}

// -o X.h5 and -o X write different run files but the same checkpoint, report and work folder
// (their names drop .h5): a run holds the checkpoint's lock too. Until 2026-12-17 a second run
// with -o X overwrote the checkpoint and report of a live run with -o X.h5.
TEST_CASE("a run with the same side files as a live one is refused", "[output][lock]") {
  using sift::coupling::OutputLock;
  const fs::path dir = scratch_dir("side_lock");
  const std::string live = (dir / "run.h5").string(), other = (dir / "run").string();
  const OutputLock held(sift::coupling::checkpoint_path(live));  // as the live run holds it
  const auto r = run_sift_within(60, "run " + case_path("quick.toml") + " -o " + other + " -q");
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(has(r.output, (dir / "run.ckpt.h5").string() + ": is being written by another sift process"));
  CHECK_FALSE(fs::exists(other + ".partial"));
  CHECK_FALSE(fs::exists(dir / "run_report"));
  fs::remove_all(dir);
}

// Paths that could only fail after the DEM are refused before it (exit 2, naming the path):
// a side file's name too long for the file system, --report naming a file of the run itself,
// and LAMMPS's work folder taken by a file. Before 2026-12-17 each ran the DEM (or part of it)
// and then failed with a raw filesystem error, exit 3.
TEST_CASE("side-file paths are checked before the run starts", "[output]") {
  const fs::path dir = scratch_dir("side_paths");
  const std::string quick = case_path("quick.toml");
  {
    // 244 + ".h5.partial" is a valid name (255 bytes); the checkpoint's temporary name
    // (244 + ".ckpt.h5.tmp", 256 bytes) is not.
    const std::string out = (dir / (std::string(244, 'n') + ".h5")).string();
    const auto r = run_sift_within(60, "run " + quick + " -o " + out + " -q");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(has(r.output, "the checkpoint's temporary file: the file name is"));
    CHECK(has(r.output, "longer than the"));
    CHECK_FALSE(fs::exists(out + ".partial"));
  }
  {
    const std::string out = (dir / "a.h5").string();
    const auto r = run_sift_within(60, "run " + quick + " -o " + out + " --report " + out + " -q");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(has(r.output, "--report names " + out + ", a file of this run"));
    CHECK_FALSE(fs::exists(out + ".partial"));
  }
  {
    std::ofstream(dir / "o.lammps") << "not a folder";
    const std::string out = (dir / "o.h5").string();
    const auto r = run_command("SIFT_LMP=/bin/true " + std::string(SIFT_EXE) + " run " + quick +
                               " -o " + out + " --set 'dem.engine=\"lammps\"' -q 2>&1");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(has(r.output, "LAMMPS's work folder beside -o names an existing file"));
    CHECK_FALSE(fs::exists(out + ".partial"));
  }
  fs::remove_all(dir);
}

TEST_CASE("a refused resume names each changed key with both values", "[output][checkpoint]") {
  using namespace sift::coupling;
  const std::string quick = case_path("quick.toml");
  const std::vector<std::string> base = {"cg.steady_window=[6,10]", "cg.windows.length=2",
                                         "cg.windows.stop=8"};
  auto with = [&](std::vector<std::string> sets) {
    sets.insert(sets.end(), base.begin(), base.end());
    return format_case(read_case(quick, sets));
  };
  const std::string was = with({"dem.t_end=10"});
  const std::string now = with({"dem.t_end=12", "cg.kernel=gauss"});
  CHECK(case_changes(was, was).empty());
  const std::string d = case_changes(was, now);
  INFO(d);
  CHECK(has(d, "dem.t_end = 12"));
  CHECK(has(d, "(the checkpoint's case: 10"));
  CHECK(has(d, "cg.kernel = \"gauss\""));
  CHECK_FALSE(has(d, "dem.angle"));
}

// --force replaces an earlier output, never an input or a non-file: `sift cg RUN -o RUN --force`
// kept only /cg and /fit of the run (its frames gone), `sift pde CASE -o CASE --force` made the
// case an HDF5 file, and -o /dev/null --force renamed a file over the device node.
TEST_CASE("an output never replaces an input or a device, even with --force", "[cli][output]") {
  const fs::path dir = scratch_dir("out_is_input");
  SECTION("sift pde CASE -o CASE --force, and -o a profile file it reads") {
    const fs::path c = dir / "p.toml", prof = dir / "phi.dat";
    std::ofstream(prof) << "0 0.5\n1 0.5\n";
    std::ofstream(c) << "[pde]\nq = 1.0\ndepth = 1.0\nt_end = 0.1\n"
                        "initial = { kind = \"profile\", file = \"phi.dat\" }\n";
    for (const fs::path& target : {c, prof}) {
      const auto r = run_sift_within(60, "pde " + c.string() + " -o " + target.string() + " --force -q");
      INFO(r.output);
      CHECK(r.status == 2);
      CHECK(has(r.output, "-o would write over an input"));
    }
    std::ifstream in(c);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(text.starts_with("[pde]"));
  }
  SECTION("sift cg RUN -o RUN --force") {
    const fs::path in = dir / "in.h5";
    {
      sift::h5::File f(in.string(), sift::h5::File::Mode::create_truncate);
      f.root().set_attr("case_toml", "[dem]\n");
    }
    const auto r = run_sift_within(60, "cg " + in.string() + " -o " + in.string() + " --force -q");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(has(r.output, "-o would write over an input"));
    sift::h5::File f(in.string(), sift::h5::File::Mode::read_only);
    CHECK(f.root().has_attr("case_toml"));
  }
  SECTION("-o a named pipe --force (as /dev/null would be)") {
    const fs::path fifo = dir / "pipe";
    fs::remove(fifo);
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    const auto r = run_sift_within(60, "pde " + case_path("pde-homogeneous.toml") + " -o " +
                                      fifo.string() + " --force -q");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(has(r.output, "not a regular file"));
    CHECK(fs::is_fifo(fifo));
  }
}

// A report folder or a sweep folder serves one writer: two runs with their own -o and one
// --report mixed their summaries and figures, and a second sweep into a folder marked the
// first one's runs "failed" in their logs and the summary. Held here as another process would
// hold them; and --report into the case's own folder (which overwrote a user's summary.md).
TEST_CASE("a report folder and a sweep folder take one writer at a time", "[cli][output]") {
  using sift::coupling::OutputLock;
  const fs::path dir = scratch_dir("folder_locks");
  SECTION("sift run --report FOLDER while another run holds it") {
    const fs::path rep = dir / "rep";
    const OutputLock held(rep.string());
    const auto r = run_sift_within(60, "run " + case_path("quick.toml") + " -o " +
                                      (dir / "a.h5").string() + " --report " + rep.string() +
                                      "/ -q");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(has(r.output, "is being written by another sift process"));
    CHECK_FALSE(fs::exists(dir / "a.h5.partial"));
  }
  SECTION("sift run --report into the case's folder") {
    const fs::path c = dir / "q.toml";
    fs::copy_file(case_path("quick.toml"), c, fs::copy_options::overwrite_existing);
    const auto r = run_sift_within(60, "run " + c.string() + " -o " + (dir / "b.h5").string() +
                                      " --report " + dir.string() + " -q");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(has(r.output, "an input of this run"));
  }
  SECTION("sift sweep into a folder another sweep holds") {
    const fs::path sweep = dir / "s.sweep.toml", out = dir / "s_sweep";
    std::ofstream(sweep) << "base = \"" << case_path("quick.toml") << "\"\n[axes]\n\"dem.seed\" = [1, 2]\n";
    fs::create_directories(out);
    const OutputLock held((out / "sweep").string());
    const auto r = run_sift_within(60, "sweep " + sweep.string() + " -o " + out.string() + " -q");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(has(r.output, "is being written by another sift process"));
    CHECK_FALSE(fs::exists(out / "000-seed-1.log"));
  }
}
