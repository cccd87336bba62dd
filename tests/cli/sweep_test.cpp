// `sift sweep` input checks: every run of a study is validated before any starts, and a bad
// sweep file or value is exit 2 naming the sweep file, line and key. (Running sweeps:
// sweep_slow_test.cpp.)
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <vector>

#include "cli/support/run_sift.hpp"

namespace fs = std::filesystem;

namespace {
std::string write_sweep(const fs::path& dir, const std::string& body) {
  const fs::path p = dir / "study.toml";
  std::ofstream(p) << "base = \"" << case_path("quick.toml") << "\"\n" << body;
  return p.string();
}
}  // namespace

TEST_CASE("a sweep with a bad value in one run is refused before any run starts", "[cli][sweep]") {
  const fs::path dir = scratch_dir("sweep_bad");
  const fs::path out = dir / "out";
  const std::string sweep = write_sweep(dir, "[axes]\n\"dem.size_ratio\" = [1.5, 2.0]\n"
                                             "\"dem.seed\" = [1, -3]\n");
  const auto r = run_sift("sweep " + sweep + " -q -o " + out.string());
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(r.output.find("study.toml:4") != std::string::npos);  // the line of the seed axis
  CHECK(r.output.find("dem.seed") != std::string::npos);
  CHECK(r.output.find("-3") != std::string::npos);
  CHECK_FALSE(fs::exists(out));  // nothing started, nothing written
  fs::remove_all(dir);
}

TEST_CASE("bad sweep files: unknown key, missing base, empty axis, unknown case key", "[cli][sweep]") {
  const fs::path dir = scratch_dir("sweep_keys");
  auto many = [](int n) {  // "100, 101, ...": n distinct values
    std::string out;
    for (int k = 0; k < n; ++k) out += (k ? ", " : "") + std::to_string(100 + k);
    return out;
  };
  struct Bad {
    std::string text, expect;
  };
  const Bad cases[] = {
      {"base = \"" + case_path("quick.toml") + "\"\nrepeat = 3\n", "unknown sweep key"},
      {"[axes]\n\"dem.seed\" = [1, 2]\n", "base"},
      {"base = \"nowhere.toml\"\n", "file not found"},
      {"base = \"" + case_path("quick.toml") + "\"\n[axes]\n\"dem.seed\" = []\n", "non-empty list"},
      {"base = \"" + case_path("quick.toml") + "\"\n[set]\n\"dem.sizeratio\" = 2.0\n", "did you mean"},
      {"base = \"" + case_path("quick.toml") + "\"\nthreads_per_rank = 0\n", "threads_per_rank"},
      // 20 x 20 x 30 = 12 000 runs: refused at once (it used to plan for minutes).
      {"base = \"" + case_path("quick.toml") + "\"\n[axes]\n\"dem.seed\" = [" + many(20) +
           "]\n\"dem.t_end\" = [" + many(20) + "]\n\"cg.blocks\" = [" + many(30) + "]\n",
       "more than 10000 runs (dem.seed x 20, dem.t_end x 20, cg.blocks x 30)"},
  };
  for (const auto& b : cases) {
    const fs::path p = dir / "bad.toml";
    std::ofstream(p) << b.text;
    const auto r = run_sift("sweep " + p.string() + " -q -o " + (dir / "out").string());
    INFO(b.text << "\n-> " << r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find(b.expect) != std::string::npos);
    CHECK(r.output.find("bad.toml") != std::string::npos);
  }
  fs::remove_all(dir);
}

TEST_CASE("sift sweep --dry-run lists every run of the product and starts none", "[cli][sweep]") {
  const fs::path dir = scratch_dir("sweep_dry");
  const std::string sweep = write_sweep(dir, "[axes]\n\"dem.size_ratio\" = [1.5, 2.0]\n"
                                             "\"dem.seed\" = [1, 2, 3]\n");
  const auto r = run_sift("sweep " + sweep + " --dry-run -o " + (dir / "out").string());
  INFO(r.output);
  CHECK(r.status == 0);
  for (const char* name : {"000-size_ratio-1.5-seed-1", "002-size_ratio-1.5-seed-3",
                           "003-size_ratio-2.0-seed-1", "005-size_ratio-2.0-seed-3"})
    CHECK(r.output.find(name) != std::string::npos);
  CHECK(r.output.find("006-") == std::string::npos);  // 2 x 3 runs, no more
  CHECK_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST_CASE("long axis values give short and distinct run names",
          "[cli][sweep]") {
  const fs::path dir = scratch_dir("sweep_long_names");
  // Two output-time lists alike in their first 40 characters: each label is cut to a prefix
  // and a hash of the whole value (a 300-character name stopped the sweep: File name too long).
  std::string a = "[", b = "[";
  for (int k = 1; k <= 40; ++k) {
    a += std::to_string(k) + ".0, ";
    b += std::to_string(k) + ".0, ";
  }
  a += "41.0]";
  b += "42.0]";
  const std::string sweep =
      write_sweep(dir, "[set]\n\"pde.t_end\" = 50.0\n[axes]\n\"pde.output_times\" = [" + a + ", " + b + "]\n");
  const auto r = run_sift("sweep " + sweep + " --dry-run -o " + (dir / "out").string());
  INFO(r.output);
  CHECK(r.status == 0);
  std::vector<std::string> names;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("00", 0) == 0) names.push_back(line.substr(0, line.find(' ')));
  REQUIRE(names.size() == 2);
  CHECK(names[0] != names[1]);
  for (const auto& n : names) CHECK(n.size() < 60);
  fs::remove_all(dir);
}
