// Crash safety of run files: NAME.h5.partial until commit, never overwrite without --force.
#include <catch2/catch.hpp>

#include <filesystem>
#include <unistd.h>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/io/checkpoint.hpp"
#include "sift/coupling/io/run_file.hpp"
#include "sift/h5/h5.hpp"
#include "sift/error.hpp"

namespace fs = std::filesystem;
using sift::coupling::RunFile;

namespace {
std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".h5")).string();
}
}  // namespace

TEST_CASE("an uncommitted run file stays .partial and holds what was flushed", "[runfile]") {
  const std::string path = temp_path("sift_partial");
  fs::remove(path);
  fs::remove(path + ".partial");
  {
    RunFile rf(path, false);
    rf.write_header(sift::coupling::read_case_text("", "empty.toml"));
    rf.root().write("pde/t", std::vector<double>{0.5, 1.0});
    rf.flush();
    // destroyed without commit(): as if the run had been interrupted
  }
  CHECK_FALSE(fs::exists(path));
  REQUIRE(fs::exists(path + ".partial"));
  sift::h5::File f(path + ".partial", sift::h5::File::Mode::read_only);
  CHECK(f.root().read_double("pde/t") == std::vector<double>{0.5, 1.0});
  CHECK(f.root().attr_string("case_toml").find("[dem]") != std::string::npos);
  fs::remove(path + ".partial");
}

TEST_CASE("commit renames, and an existing output needs force", "[runfile]") {
  const std::string path = temp_path("sift_commit");
  fs::remove(path);
  {
    RunFile rf(path, false);
    rf.root().write("x", std::vector<double>{1.0});
    rf.commit();
  }
  CHECK(fs::exists(path));
  CHECK_FALSE(fs::exists(path + ".partial"));
  CHECK_THROWS_AS(RunFile(path, false), sift::IoError);
  {
    RunFile rf(path, true);
    rf.root().write("x", std::vector<double>{2.0});
    rf.commit();
  }
  sift::h5::File f(path, sift::h5::File::Mode::read_only);
  CHECK(f.root().read_double("x") == std::vector<double>{2.0});
  fs::remove(path);
}

// A run file's case tells a rerun of the same case from another case, and a run made before sift
// run honoured [pde]'s q, D, depth and initial state (whose text carries no marker and every
// key's value, and whose analysis ignored those) from both: that is what a sweep or crosscheck
// tells its user when it finds one (DESIGN §6).
TEST_CASE("a run file's case: same, another, or an analysis without [pde]'s keys", "[runfile]") {
  using sift::coupling::RunFileCase;
  using sift::coupling::read_case_text;
  const std::string path = temp_path("sift_made_from");
  const std::string base = "[dem]\nangle = 24.0\n";
  const auto plain = read_case_text(base, "study.toml");
  const auto with_q = read_case_text(base + "[pde]\nq = 0.3\n", "study.toml");
  auto write = [&](const std::string& case_text) {
    fs::remove(path);
    RunFile rf(path, false);
    rf.write_header(plain);
    rf.root().set_attr("case_toml", case_text);
    rf.commit();
  };
  // As the older sift stored it: no marker, and [pde]'s q, D, depth and initial state as values.
  std::string old = sift::coupling::format_case(plain);
  const std::string marker = sift::coupling::case_text_marker;
  REQUIRE(old.starts_with(marker));
  old.erase(0, marker.size());
  const std::size_t pde = old.find("[pde]\n");
  REQUIRE(pde != std::string::npos);
  old.insert(pde + 6, "q = 1.0\ndiffusivity = 0.0\ndepth = 1.0\n");
  write(old);
  CHECK(sift::coupling::run_file_case(path, plain) == RunFileCase::same);
  CHECK(sift::coupling::run_file_case(path, with_q) == RunFileCase::analysis_without_pde_keys);
  CHECK(sift::coupling::run_file_case(path, read_case_text("[dem]\nangle = 23.0\n[pde]\nq = 0.3\n",
                                                           "study.toml")) == RunFileCase::other);
  // Limits are no parameters: an old text whose [limits] the present checks would refuse it by
  // (a bound tightened or added since) is still this case's run.
  std::string tight = old;
  const std::size_t lim = tight.find("max_particles = ");
  REQUIRE(lim != std::string::npos);
  tight.replace(lim, tight.find('\n', lim) - lim, "max_particles = 10.0");
  write(tight);
  CHECK(sift::coupling::run_file_case(path, plain) == RunFileCase::same);
  // Written by this sift, without q: a case that gives q is another case.
  write(sift::coupling::format_case(plain));
  CHECK(sift::coupling::run_file_case(path, plain) == RunFileCase::same);
  CHECK(sift::coupling::run_file_case(path, with_q) == RunFileCase::other);
  fs::remove(path);
}

// A checkpoint carries a hash of its data: one changed value (a flipped bit on disk, a damaged
// copy) is refused at resume instead of continuing silently into another run; the intact file
// reads, and the hash does not depend on the order the data were written in.
TEST_CASE("a corrupted checkpoint is refused", "[runfile][checkpoint]") {
  const std::string path = temp_path("sift_ckpt_hash");
  const std::vector<double> x{1.0, 2.0, 3.0};
  const std::vector<std::int64_t> k{7, 8};
  sift::coupling::write_checkpoint_file(path, "[dem]\n", [&](const sift::h5::Group& root) {
    root.write("state/x", x);
    root.write("state/k", std::span<const std::int64_t>(k), sift::h5::Dims{2});
  });
  std::string text;
  int reads = 0;
  sift::coupling::read_checkpoint_file(path, &text, [&](const sift::h5::Group&) { ++reads; });
  CHECK(reads == 1);
  CHECK(text == "[dem]\n");
  {
    sift::h5::File f(path, sift::h5::File::Mode::read_write);
    // The same data written in the other order hash alike.
    const std::string other = path + ".other";
    sift::h5::File g(other, sift::h5::File::Mode::create_truncate);
    g.root().write("state/k", std::span<const std::int64_t>(k), sift::h5::Dims{2});
    g.root().write("state/x", x);
    CHECK(g.root().data_hash() == f.root().data_hash());
    g.close();
    fs::remove(other);
    f.root().write("state/x", std::vector<double>{1.0, 2.0, 3.0000000000000004});  // one ulp
  }
  CHECK_THROWS_WITH(
      sift::coupling::read_checkpoint_file(path, nullptr, [](const sift::h5::Group&) {}),
      Catch::Contains("corrupted"));
  fs::remove(path);
}
