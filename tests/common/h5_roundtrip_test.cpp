// Every dataset shape and attribute kind of DESIGN §8 written and read back bit-exactly.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <numeric>
#include <unistd.h>

#include "sift/error.hpp"
#include "sift/h5/h5.hpp"

using sift::h5::Dims;
using sift::h5::File;

namespace {
std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          (name + "_" + std::to_string(::getpid()) + ".h5")).string();
}
std::vector<double> ramp(std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = 0.1 * static_cast<double>(i) - 1.0 / 3.0;
  return v;
}
}  // namespace

TEST_CASE("h5 round trip of every run-file dataset shape", "[h5]") {
  const std::string path = temp_path("sift_h5_roundtrip");
  const std::size_t nt = 4, nz = 7, nw = 3, m = 5;
  const std::vector<std::pair<std::string, Dims>> shapes = {
      {"pde/t", {nt}},                          // (nt)
      {"pde/phi", {nt, nz}},                    // (nt x nz)
      {"cg/velocity_s", {nw, nz, 3}},           // (nw x nz x 3)
      {"cg/stress", {nw, nz, 3, 3}},            // (nw x nz x 3 x 3)
      {"dem/frames/000001/position", {m, 3}},   // (N x 3)
  };
  {
    File f(path, File::Mode::create_truncate);
    auto root = f.root();
    for (const auto& [name, dims] : shapes) {
      std::size_t n = 1;
      for (auto d : dims) n *= d;
      root.write(name, ramp(n), dims);
    }
    std::vector<std::int64_t> idx(m);
    std::iota(idx.begin(), idx.end(), 10);
    root.write("dem/frames/000001/contacts/i", std::span<const std::int64_t>(idx), Dims{m});
    std::vector<std::int32_t> species = {0, 1, 2, 1, 0};
    root.write("dem/frames/000001/species", std::span<const std::int32_t>(species), Dims{m});
    auto pde = root.require_group("pde");
    pde.set_attr("q", 0.123456789012345);
    pde.set_attr("cells", 400);
    pde.set_attr("model", "gray-thornton");
    const std::vector<double> g = {0.4, 0.0, -0.9};
    root.require_group("dem").set_attr("gravity", std::span<const double>(g));
    root.set_attr("case_toml", "[dem]\nangle = 25.0\n\"quoted\" = 'ü'\n");
  }
  File f(path, File::Mode::read_only);
  auto root = f.root();
  for (const auto& [name, dims] : shapes) {
    Dims got;
    const auto v = root.read_double(name, &got);
    INFO(name);
    REQUIRE(got == dims);
    CHECK(v == ramp(v.size()));
  }
  const auto idx = root.read_int64("dem/frames/000001/contacts/i");
  CHECK(idx == std::vector<std::int64_t>{10, 11, 12, 13, 14});
  const auto species = root.read_int64("dem/frames/000001/species");
  CHECK(species == std::vector<std::int64_t>{0, 1, 2, 1, 0});
  const auto pde = root.open_group("pde");
  CHECK(pde.attr_double("q") == 0.123456789012345);
  CHECK(pde.attr_int64("cells") == 400);
  CHECK(pde.attr_string("model") == "gray-thornton");
  CHECK(root.open_group("dem").attr_doubles("gravity") == std::vector<double>{0.4, 0.0, -0.9});
  CHECK(root.attr_string("case_toml") == "[dem]\nangle = 25.0\n\"quoted\" = 'ü'\n");
  CHECK(root.exists("dem/frames/000001/contacts"));
  CHECK_FALSE(root.exists("dem/frames/000002"));
  std::filesystem::remove(path);
}

TEST_CASE("h5 errors name the file and the object", "[h5]") {
  const std::string path = temp_path("sift_h5_errors");
  File f(path, File::Mode::create_truncate);
  auto root = f.root();
  try {
    root.read_double("pde/phi");
    FAIL("reading a missing dataset must throw");
  } catch (const sift::IoError& e) {
    CHECK(e.path() == path);
    CHECK(e.object() == "/pde/phi");
  }
  CHECK_THROWS_AS(root.write("x", std::vector<double>(5), Dims{2, 3}), sift::IoError);
  CHECK_THROWS_AS(File("/nonexistent-dir/x.h5", File::Mode::create_truncate), sift::IoError);
  // Indices stored as floats (an edited run file): HDF5 would truncate 320.5 to 320 on read.
  root.write("i", std::vector<double>{320.5, 1.0});
  try {
    root.read_int64("i");
    FAIL("an integer read of a float dataset must throw");
  } catch (const sift::IoError& e) {
    CHECK(e.object() == "/i");
    CHECK(std::string(e.what()).find("not an integer dataset") != std::string::npos);
  }
  const std::vector<std::int64_t> counts{3, 4};
  root.write("n", std::span<const std::int64_t>(counts), Dims{2});
  CHECK(root.read_double("n") == std::vector<double>{3.0, 4.0});  // exact: allowed
  std::filesystem::remove(path);
}
