// Hostile input (issue 16): every bad input is exit 2 with one message line naming the file (and
// line), the key or item, the value quoted at most a few hundred characters, and what is allowed.
// Files under tests/cli/bad/profiles/ (case + profile, "# expect: TEXT" first) and
// tests/cli/bad/sweep/ (sweep files, the same) are run here; big inputs are generated into a
// scratch folder, never committed. tests/cli/bad/*.toml (bad_input_test.cpp) and
// tests/cli/bad/interop/*.bad (interop_bad_input_test.cpp) hold the other classes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "cli/support/run_sift.hpp"
#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/io/frames_writer.hpp"
#include "sift/coupling/io/run_file.hpp"

namespace fs = std::filesystem;

namespace {

std::string first_line_expect(const fs::path& f) {
  std::ifstream in(f);
  std::string first;
  std::getline(in, first);
  const std::string tag = "# expect: ";
  REQUIRE(first.rfind(tag, 0) == 0);
  return first.substr(tag.size());
}

// Exit 2, the expected text, one short line.
void require_refused(const SiftResult& r, const std::string& expect) {
  INFO(r.output.substr(0, 2000));
  CHECK(r.status == 2);
  CHECK(r.output.find(expect) != std::string::npos);
  CHECK(r.output.rfind("error: ", 0) == 0);
  CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
  CHECK(r.output.size() < 1500);
}

std::vector<fs::path> files_in(const std::string& sub, const std::string& suffix) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(fs::path(SIFT_SOURCE_DIR) / "tests/cli/bad" / sub))
    if (e.path().string().ends_with(suffix)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

}  // namespace

TEST_CASE("profile files: only blank lines and comments are skipped, numbers are finite",
          "[cli][hostile]") {
  const auto cases = files_in("profiles", ".toml");
  REQUIRE(cases.size() >= 6);
  for (const auto& c : cases) {
    INFO(c.filename().string());
    require_refused(run_sift("check " + c.string()), first_line_expect(c));
  }
  // A byte-order mark is not a comment: the first row is read.
  const fs::path dir = scratch_dir("hostile_bom");
  write(dir / "bom.dat", "\xEF\xBB\xBF" "0.0 0.5\n0.5 0.5 # mid\n\n# end\n1.0 0.5\r\n");
  write(dir / "case.toml", "[pde]\ndepth = 1.0\ninitial = { kind = \"profile\", file = \"bom.dat\" }\n");
  const auto r = run_sift("check " + (dir / "case.toml").string());
  INFO(r.output);
  CHECK(r.status == 0);
  fs::create_directories(dir / "dir.dat");
  write(dir / "case.toml", "[pde]\ndepth = 1.0\ninitial = { kind = \"profile\", file = \"dir.dat\" }\n");
  require_refused(run_sift("check " + (dir / "case.toml").string()), "dir.dat is a directory");
  fs::remove_all(dir);
}

TEST_CASE("sweep files: a key in both [set] and [axes] is refused naming both lines",
          "[cli][hostile][sweep]") {
  const auto sweeps = files_in("sweep", ".sweep.toml");
  REQUIRE(sweeps.size() >= 2);
  const fs::path dir = scratch_dir("hostile_sweep");
  for (const auto& s : sweeps) {
    INFO(s.filename().string());
    require_refused(run_sift("sweep " + s.string() + " --dry-run -o " + (dir / "out").string()),
                    first_line_expect(s));
  }
  fs::remove_all(dir);
}

TEST_CASE("inputs too large or too deep for the parsers are refused before parsing",
          "[cli][hostile]") {
  const fs::path dir = scratch_dir("hostile_big");
  // A 100 kB dotted key: toml++ recursed once per part and overflowed the stack (SIGSEGV).
  std::string key;
  while (key.size() < 100000) key += "a.";
  write(dir / "dotted.toml", key + "a = 1\n");
  require_refused(run_sift("check " + (dir / "dotted.toml").string()),
                  "dotted.toml:1: key 'a.a.a.a");
  CHECK(run_sift("check " + (dir / "dotted.toml").string()).output.find("more than 16 parts") !=
        std::string::npos);
  // Deep inline tables, the same in --set.
  std::string deep = "x = ";
  for (int k = 0; k < 20000; ++k) deep += "{a=";
  write(dir / "deep.toml", deep + "\n");
  require_refused(run_sift("check " + (dir / "deep.toml").string()), "nested more than 32 deep");
  const std::string case_file = case_path("pde-homogeneous.toml");
  require_refused(run_sift("check " + case_file + " --set 'pde.output_times=" + std::string(500, '[') +
                           "'"),
                  "--set:1: arrays or inline tables nested more than 32 deep");
  // A 5 MB case file: refused by its size (it was read whole); /dev/zero gave std::bad_alloc.
  write(dir / "big.toml", "[cg]\nkernel = \"" + std::string(5'000'000, 'x') + "\"\n");
  require_refused(run_sift("check " + (dir / "big.toml").string()), "big.toml: the case file is larger than 1 MiB");
  require_refused(run_sift("check /dev/zero"), "/dev/zero: the case file is not a regular file");
  fs::remove_all(dir);
}

TEST_CASE("a long value is quoted at most a few hundred characters", "[cli][hostile]") {
  const fs::path dir = scratch_dir("hostile_long");
  write(dir / "long.sweep.toml",
        "base = \"" + case_path("quick.toml") + "\"\nthreads_per_rank = \"" + std::string(900'000, 'y') +
            "\"\n");
  const auto r = run_sift("sweep " + (dir / "long.sweep.toml").string() + " --dry-run");
  require_refused(r, "long.sweep.toml:2: key 'threads_per_rank' = 'yyyy");
  CHECK(r.output.find("\u2026(900002 bytes)") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("a --set value is one line, a key is set once, and an unknown command is named", "[cli][hostile]") {
  const std::string case_file = case_path("pde-homogeneous.toml");
  // The newline's rest (pde.depth=3) was read by TOML and silently dropped.
  require_refused(run_sift("check " + case_file + " --set \"$(printf 'pde.cells=40\\npde.depth = 3')\""),
                  "--set: key 'pde.cells' = 40\\npde.depth = 3: control character \\n in --set");
  // A key given twice kept the last value unsaid (TOML refuses a repeated key in a file).
  require_refused(run_sift("check " + case_file + " --set pde.cells=40 --set pde.depth=2 --set pde.cells=80"),
                  "--set: key 'pde.cells' = 80: given twice on the command line (pde.cells=40 before it)");
  require_refused(run_sift("crosscheck " + case_path("crosscheck.toml") +
                           " --set-lammps dem.friction=0.3 --set-lammps dem.friction=0.4"),
                  "--set-lammps: key 'dem.friction' = 0.4: given twice");
  // The engines and seeds are crosscheck's: dem.engine="sift" on the LAMMPS side compared sift
  // with itself and reported agreement; a LAMMPS-side seed ran one seed --seeds times.
  const std::string xc = "crosscheck " + case_path("crosscheck.toml") + " -o /nonexistent/xc";
  require_refused(run_sift(xc + " --set-lammps 'dem.engine=\"sift\"'"),
                  "--set-lammps: key 'dem.engine' = \"sift\": crosscheck runs both engines itself");
  require_refused(run_sift(xc + " --set 'dem.engine=\"lammps\"'"),
                  "--set: key 'dem.engine' = \"lammps\": crosscheck runs both engines itself");
  require_refused(run_sift(xc + " --set-lammps dem.seed=1 --seeds 3"),
                  "--set-lammps: key 'dem.seed' = 1: crosscheck gives both engines the same seeds");
  // The last seed past the schema's bound named a --set the user never gave.
  require_refused(run_sift(xc + " --set dem.seed=2147483647 --seeds 2"),
                  "--seeds: key '--seeds' = 2: dem.seed = 2147483647 and 2 seeds go past the largest seed");
  const auto r = run_sift("frobnicate");
  require_refused(r, "unknown command 'frobnicate'");
  CHECK(r.output.find("run, pde, check, cg, crosscheck, sweep") != std::string::npos);
}

TEST_CASE("usage errors say error:, and an empty -o or one with a newline is refused",
          "[cli][hostile]") {
  const std::string case_file = case_path("pde-homogeneous.toml");
  require_refused(run_sift("check"), "error: sift check: a CASE file is required");
  require_refused(run_sift("run"), "error: CASE is required");
  require_refused(run_sift("check " + case_file + " --threads 2"), "error: The following argument");
  // -o "" used to write ./pde-homogeneous_pde.h5 beside wherever sift was started.
  require_refused(run_sift("pde " + case_file + " -q -o ''"), "error: --output: an empty path");
  require_refused(run_sift("sweep " + case_path("size-ratio.sweep.toml") + " --dry-run -o ''"),
                  "error: --output: an empty path");
  // A newline in a name split the output's path over two lines of every log and table.
  require_refused(run_sift("pde " + case_file + " -q -o \"$(printf 'a\\nb.h5')\""),
                  "error: --output: control character \\n in the path 'a\\nb.h5'");
  require_refused(run_sift("run " + case_file + " -q --report \"$(printf 'r\\tx')\""),
                  "error: --report: control character \\t in the path");
}

TEST_CASE("interop: a directory given as a dump is named as such", "[cli][hostile][interop]") {
  const fs::path dir = scratch_dir("hostile_dumpdir");
  write(dir / "io.toml", "[interop]\nspecies = { \"1\" = \"small\" }\ntime_step = 0.001\n");
  write(dir / "atoms.dump", "ITEM: TIMESTEP\n0\n");
  fs::create_directories(dir / "pairs");
  require_refused(run_sift("cg --from lammps " + (dir / "atoms.dump").string() + " --contacts " +
                           (dir / "pairs").string() + " --config " + (dir / "io.toml").string() +
                           " -o " + (dir / "out.h5").string() + " -q"),
                  "pairs: is a directory");
  require_refused(run_sift("cg --from lammps " + dir.string() + " --contacts " +
                           (dir / "atoms.dump").string() + " --config " + (dir / "io.toml").string() +
                           " -o " + (dir / "out.h5").string() + " -q"),
                  dir.string() + ": is a directory");
  // A device that never ends a line (std::bad_alloc before): lines are bounded.
  require_refused(run_sift("cg --from lammps /dev/zero --contacts " + (dir / "atoms.dump").string() +
                           " --config " + (dir / "io.toml").string() + " -o " +
                           (dir / "out.h5").string() + " -q"),
                  "/dev/zero:1: line longer than 1048576 bytes");
  CHECK_FALSE(fs::exists(dir / "out.h5"));
  fs::remove_all(dir);
}

namespace {

using namespace sift::coupling;
using sift::small, sift::large, sift::base;
using namespace sift::cg;

// A small run file with stored frames every 0.02 from t = 0 to t_last, as `sift run` writes them
// (4 particles, one contact); `edit` may spoil frame k.
void write_run(const fs::path& path, double t_last,
               const std::function<void(long, Frame&)>& edit = {}) {
  const Case c = read_case_text("[dem]\nt_end = 2.0\n[output]\nframes_interval = 0.02\ncontacts = true\n",
                                "synthetic.toml");
  RunFile out(path.string(), true);
  out.write_header(c);
  for (long k = 0; k * 0.02 <= t_last + 1e-9; ++k) {
    Frame f;
    f.t = static_cast<double>(k) * 0.02;
    f.length_x = 20;
    f.length_y = 5;
    f.area = 100;
    f.gravity = Eigen::Vector3d(0.4, 0, -0.9);
    f.position = {{1, 1, 0.5}, {2, 1, 1.5}, {3, 2, 2.5}, {4, 3, 1.0}};
    f.velocity.assign(4, Eigen::Vector3d(0.1, 0, 0));
    f.radius = {0.5, 0.5, 0.75, 0.5};
    f.mass = {1, 1, 3.375, 1};
    f.species = {base, small, large, small};
    f.contacts = {Contact{0, 1, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1.5, 1, 1.0)}};
    if (edit) edit(k, f);
    write_frame(out.root(), k, f, std::vector<Eigen::Vector3d>(4, Eigen::Vector3d::Zero()), true);
  }
  out.commit();
}

}  // namespace

TEST_CASE("sift cg refuses run files it would coarse-grain wrongly", "[cli][hostile]") {
  const fs::path dir = scratch_dir("hostile_cg");
  const std::string o = " -q -o " + (dir / "out.h5").string();
  write_run(dir / "good.h5", 2.0);
  {
    const auto r = run_sift("cg " + (dir / "good.h5").string() + o);
    INFO(r.output);
    REQUIRE(r.status == 0);
    // The run's own interval (0.01, finer than its frames) is recorded as what sift cg did:
    // every stored frame, 0.02 (it said 0.01).
    sift::h5::File f((dir / "out.h5").string(), sift::h5::File::Mode::read_only);
    CHECK(has(f.root().attr_string("case_toml"), "sample_interval = 0.02\n"));
  }
  fs::remove(dir / "out.h5");
  // One that is no multiple of the frames' is refused (it recorded 0.03 and sampled unevenly).
  require_refused(run_sift("cg " + (dir / "good.h5").string() + o + " --set cg.sample_interval=0.03"),
                  "key 'cg.sample_interval' = 0.03: " + (dir / "good.h5").string() +
                      " stored a frame every 0.02: sift cg samples only those (allowed: a multiple of 0.02)");

  // Frames that stop at t = 1: later windows get no sample (their fits silently vanished).
  write_run(dir / "short.h5", 1.0);
  const auto r = run_sift("cg " + (dir / "short.h5").string() + o);
  require_refused(r, "short.h5: key 'cg.windows': transient window 12 [1.1, 1.2] has no sample");

  // A NaN position was coarse-grained silently.
  write_run(dir / "nan.h5", 2.0, [](long k, Frame& f) {
    if (k == 7) f.position[2].z() = std::numeric_limits<double>::quiet_NaN();
  });
  require_refused(run_sift("cg " + (dir / "nan.h5").string() + o),
                  "nan.h5: /dem/frames/000007: particle 2: position (3, 2, nan)");

  // An unexpected group among the frames.
  write_run(dir / "extra.h5", 2.0);
  {
    sift::h5::File f((dir / "extra.h5").string(), sift::h5::File::Mode::read_write);
    f.root().require_group("dem/frames/000007-copy");
  }
  require_refused(run_sift("cg " + (dir / "extra.h5").string() + o),
                  "extra.h5: /dem/frames/000007-copy: unexpected group among the frames");

  // A run file still being written (or left by an interrupted run).
  fs::copy_file(dir / "good.h5", dir / "run.h5.partial");
  require_refused(run_sift("cg " + (dir / "run.h5.partial").string() + o),
                  "run.h5.partial: a run file still being written, or left by an interrupted run");
  CHECK_FALSE(fs::exists(dir / "out.h5"));
  fs::remove_all(dir);
}

TEST_CASE("the environment's OpenMP thread limit is checked before a run makes any file",
          "[cli][hostile]") {
  // Under OMP_THREAD_LIMIT the engine's region got fewer threads than its row ranges and the run
  // stopped with exit 3 after making a .partial that neither a rerun nor --resume could take.
  require_refused(run_command("OMP_THREAD_LIMIT=1 " + std::string(SIFT_EXE) + " check " +
                              case_path("quick.toml") + " --set dem.threads=2 2>&1 >/dev/null"),
                  "key 'dem.threads' = 2: more threads than OMP_THREAD_LIMIT = 1 allows");
  const fs::path dir = scratch_dir("hostile_thread_limit");
  const std::string out = (dir / "run.h5").string();
  require_refused(run_command("OMP_THREAD_LIMIT=1 " + std::string(SIFT_EXE) + " run " +
                              case_path("quick.toml") + " -o " + out + " --threads 2 -q 2>&1"),
                  "more threads than OMP_THREAD_LIMIT");
  CHECK(fs::is_empty(dir));
  // A .partial without a checkpoint (a run that failed before its first): --resume cannot take
  // it, so the advice is --force alone.
  write(dir / "run.h5.partial", "");
  const auto r = run_sift("run " + case_path("quick.toml") + " -o " + out + " -q");
  require_refused(r, "no checkpoint to continue from; start over with --force");
  CHECK_FALSE(has(r.output, "--resume"));
  fs::remove_all(dir);
}

TEST_CASE("an output time past pde.t_end by round-off only is t_end, for check and pde alike",
          "[cli][hostile]") {
  // The case reader allowed 1e-9 relative beyond t_end (units round off); the solver refused
  // anything beyond, so `sift pde` failed a case `sift check` accepted.
  const fs::path dir = scratch_dir("hostile_output_time");
  const std::string sets = " --set pde.t_end=1.0 --set 'pde.output_times=[0.5,1.0000000001]'";
  CHECK(run_sift("check " + case_path("pde-inverse.toml") + sets).status == 0);
  const auto r = run_sift("pde " + case_path("pde-inverse.toml") + sets + " -q -o " +
                          (dir / "pde.h5").string());
  INFO(r.output);
  CHECK(r.status == 0);
  CHECK(fs::exists(dir / "pde.h5"));
  // Beyond round-off it is refused, by check, naming the key.
  require_refused(run_sift("check " + case_path("pde-inverse.toml") +
                           " --set pde.t_end=1.0 --set 'pde.output_times=[0.5,1.000001]'"),
                  "key 'pde.output_times'");
  fs::remove_all(dir);
}

TEST_CASE("check says when the windows are too few for the flow's state to be judged",
          "[cli][hostile]") {
  // quick.toml: windows from 0 every 15 to 285 (20); up to stop = 30 they are 3 (0, 15, 30),
  // fewer than the 4 the flow-state rule needs, so a run would end "too short to judge".
  const auto many = run_sift("check " + case_path("quick.toml"));
  CHECK(many.status == 0);
  CHECK_FALSE(has(many.output, "transient window"));
  const auto few = run_sift("check " + case_path("quick.toml") + " --set cg.windows.stop=30");
  INFO(few.output);
  CHECK(few.status == 0);
  CHECK(has(few.output, "# note: cg.windows gives 3 transient window(s) and the flow's state needs "
                        "at least 4"));
}
