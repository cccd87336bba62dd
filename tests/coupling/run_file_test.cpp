// Crash safety of run files: NAME.h5.partial until commit, never overwrite without --force.
#include <catch2/catch.hpp>

#include <filesystem>
#include <unistd.h>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/io/run_file.hpp"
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
