// The case reader: defaults, SI conversion, overrides, derived values and the round trip.
#include <catch2/catch.hpp>

#include <cmath>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/case/case_schema.hpp"
#include "sift/coupling/pipeline/seeded_pde.hpp"
#include "sift/error.hpp"

using sift::ConfigError;
using sift::coupling::format_case;
using sift::coupling::read_case;
using sift::coupling::read_case_text;

TEST_CASE("an empty case takes every documented default", "[case]") {
  const auto c = read_case_text("", "empty.toml");
  CHECK(c.dem.angle_deg == 25.0);
  CHECK(c.dem.time_step == Approx(c.dem.contact_time / 50).epsilon(1e-15));
  // equal volumes: n_large = n_small / ratio^3
  CHECK(c.dem.n_large == static_cast<int>(std::lround(c.dem.n_small / std::pow(1.5, 3))));
  CHECK(c.cg.steady_t1 == c.dem.t_end);
  CHECK(c.cg.windows.stop + c.cg.windows.length == Approx(c.dem.t_end));
  CHECK_FALSE(c.units.si);
  for (const auto& spec : sift::coupling::case_schema()) {
    INFO(spec.key);
    CHECK_FALSE(spec.doc.empty());
    CHECK_FALSE(spec.allowed.empty());
  }
}

TEST_CASE("the SI paper case converts to the paper's scaled values", "[case]") {
  const auto c = read_case(std::string(SIFT_SOURCE_DIR) + "/cases/paper-r1.5.toml");
  REQUIRE(c.units.si);
  // t_c = 0.005 sqrt(d_s/g) exactly as the paper states it; box 83.3 x 5 d_s.
  CHECK(c.dem.contact_time == Approx(0.005).epsilon(1e-6));
  CHECK(c.dem.time_step == Approx(1e-4).epsilon(1e-6));
  CHECK(c.dem.length == Approx(83.3).epsilon(1e-12));
  CHECK(c.dem.width == Approx(5.0).epsilon(1e-12));
  CHECK(c.dem.t_end == Approx(100.0 / std::sqrt(0.0006 / 9.81)).epsilon(1e-12));
  CHECK(c.cg.width == Approx(1.0).epsilon(1e-12));
  CHECK(c.dem.n_small == 5000);
  CHECK(c.dem.n_large == 1481);
}

TEST_CASE("resolved case text reads back to the same case", "[case]") {
  for (const char* name : {"paper-r1.5.toml", "pde-inverse.toml", "pde-profile.toml"}) {
    INFO(name);
    const auto path = std::string(SIFT_SOURCE_DIR) + "/cases/" + name;
    const auto a = read_case(path);
    // Profile files resolve relative to the case file, so read back under the same name.
    const auto b = read_case_text(format_case(a), path);
    CHECK(format_case(b) == format_case(a));
    CHECK(b.dem.contact_time == a.dem.contact_time);
    CHECK(b.pde.initial.profile.value == a.pde.initial.profile.value);
  }
}

// The resolved text is what a checkpoint and a run file store, and what a resume or a
// re-analysis (`sift cg RUN.h5`, a run of the stored case) reads: read back, it must do what the
// case did, not only print the same. A default written as a value reads back as given, and
// pde.cells given means another grid for sift run's PDE (100 cells unless given): until
// 2026-12-17 a re-analysis from the stored text fitted its PDE on 200 cells.
TEST_CASE("resolved case text reads back with the same grid for sift run's PDE", "[case]") {
  using sift::coupling::seeded_pde;
  const std::vector<double> phi0(100, 0.5), times{1.0};
  for (const char* name : {"quick.toml", "paper-r1.5-soft.toml", "pde-inverse.toml"}) {
    INFO(name);
    const auto path = std::string(SIFT_SOURCE_DIR) + "/cases/" + name;
    const auto a = read_case(path);
    const auto b = read_case_text(format_case(a), path);
    CHECK(b.is_given("pde.cells") == a.is_given("pde.cells"));
    CHECK(seeded_pde(b, 0.01, 0.001, 1.0, phi0, times).cells ==
          seeded_pde(a, 0.01, 0.001, 1.0, phi0, times).cells);
  }
  CHECK(seeded_pde(read_case_text("", "none.toml"), 0.01, 0.001, 1.0, phi0, times).cells == 100);
  // Given, even with the default's value, it stays given.
  const auto given = read_case_text("[pde]\ncells = 200\n", "given.toml");
  const auto back = read_case_text(format_case(given), "given.toml");
  CHECK(back.is_given("pde.cells"));
  CHECK(seeded_pde(back, 0.01, 0.001, 1.0, phi0, times).cells == 200);
}

TEST_CASE("overrides (--set) are validated like the file", "[case]") {
  const auto c = read_case_text("[dem]\nangle = 20.0\n", "a.toml",
                                {"dem.angle=30", "cg.kernel=gauss", "pde.output_times=[0.1, 0.2]"});
  CHECK(c.dem.angle_deg == 30.0);
  CHECK(c.cg.kernel == sift::cg::KernelKind::gauss);
  CHECK(c.pde.output_times == std::vector<double>{0.1, 0.2});
  CHECK_THROWS_AS(read_case_text("", "a.toml", {"dem.angle=95"}), ConfigError);
  CHECK_THROWS_AS(read_case_text("", "a.toml", {"cg.kernal=gauss"}), ConfigError);
  CHECK_THROWS_AS(read_case_text("", "a.toml", {"dem.angle"}), ConfigError);
  try {
    read_case_text("", "a.toml", {"cg.kernel=gaus"});
    FAIL("an unknown kernel must be refused");
  } catch (const ConfigError& e) {
    CHECK(e.file() == "--set");
    CHECK(e.key() == "cg.kernel");
    CHECK(std::string(e.what()).find("\"gauss\"") != std::string::npos);
  }
}

TEST_CASE("errors carry file, line, key and value", "[case]") {
  try {
    read_case_text("[dem]\nn_small = 10\n\n[cg]\nkernal = \"lucy\"\n", "x.toml");
    FAIL("unknown key must be refused");
  } catch (const ConfigError& e) {
    CHECK(e.file() == "x.toml");
    CHECK(e.line() == 5);
    CHECK(e.key() == "cg.kernal");
    CHECK(std::string(e.what()).find("did you mean 'cg.kernel'") != std::string::npos);
  }
  try {
    read_case_text("[dem]\ncontact_time = 0.005\ntime_step = 0.001\n", "y.toml");
    FAIL("time_step > contact_time/10 must be refused");
  } catch (const ConfigError& e) {
    CHECK(e.line() == 3);
    CHECK(e.key() == "dem.time_step");
  }
  // ... unless the case says so
  const auto c = read_case_text(
      "[dem]\ncontact_time = 0.005\ntime_step = 0.001\nallow_large_time_step = true\n", "y.toml");
  CHECK(c.dem.time_step == 0.001);
}

TEST_CASE("nearest key suggestions", "[case]") {
  CHECK(sift::coupling::nearest_key("dem.angel") == "dem.angle");
  CHECK(sift::coupling::nearest_key("pde.diffusion") == "pde.diffusivity");
  CHECK(sift::coupling::nearest_key("cg.widht") == "cg.width");
  // Outside its table: the same key in its table.
  CHECK(sift::coupling::nearest_key("restitution") == "dem.restitution");
  CHECK(sift::coupling::nearest_key("dem.unit.d_s") == "dem.units.d_s");
  CHECK(sift::coupling::nearest_key("cg.length") == "cg.windows.length");  // not dem.length
  // Far from every key: no guess (these suggested 'pde.q').
  CHECK(sift::coupling::nearest_key("axes").empty());
  CHECK(sift::coupling::nearest_key("dem.").empty());
  // A table where a value belongs names a key of that table; a sweep's keys point to sift sweep.
  for (const char* text : {"dem = 5\n", "[[dem]]\nangle = 25.0\n"}) {
    try {
      sift::coupling::read_case_text(text, "t.toml");
      FAIL("accepted " << text);
    } catch (const sift::ConfigError& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK(what.find("pde.q") == std::string::npos);
      CHECK(what.find("[dem] with keys such as 'dem.") != std::string::npos);
    }
  }
  try {
    sift::coupling::read_case_text("", "t.toml", {"dem=5"});
    FAIL("accepted --set dem=5");
  } catch (const sift::ConfigError& e) {
    CHECK(std::string(e.what()).find("a table, not a value") != std::string::npos);
  }
  try {
    sift::coupling::read_case_text("base = \"demo.toml\"\n[axes]\n\"dem.seed\" = [1, 2]\n", "s.toml");
    FAIL("accepted a sweep");
  } catch (const sift::ConfigError& e) {
    CHECK(std::string(e.what()).find("sift sweep") != std::string::npos);
  }
}

TEST_CASE("bounds of dimensional keys apply in scaled units, so SI cases round-trip", "[case]") {
  // Found by the fuzzer: with d_s = 20 m the default skin (0.2 d_s) prints as 4 m, which a bound
  // checked in user units refused on reading back.
  const std::string text = "[dem.units]\nd_s = 20.0\ndensity = 2400.0\ngravity = 9.81\n";
  const auto a = read_case_text(text, "si.toml");
  CHECK(a.dem.skin == Approx(0.2));
  const auto b = read_case_text(format_case(a), "si.toml");
  CHECK(format_case(b) == format_case(a));
  CHECK_THROWS_AS(read_case_text(text + "[dem]\nskin = 60.0\n", "si.toml"), ConfigError);  // 3 d_s
  // The refusal names the value in scaled units and the bound in the case's SI units.
  try {
    read_case_text(text + "[dem]\nskin = 60.0\n", "si.toml");
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("60 m is 3 d_s") != std::string::npos);
    CHECK(what.find("(0, 2] d_s, that is (0, 40] m") != std::string::npos);
  }
}

TEST_CASE("frames of another code are not held to sift's engine rules", "[case]") {
  // Strongly damped contacts at tc/50 and contacts too soft for the default layer: sift's
  // engine cannot run them, another code's frames may come from them.
  for (const char* text : {"[dem]\nrestitution = 1e-3\n", "[dem]\ncontact_time = 0.5\n"}) {
    INFO(text);
    CHECK_THROWS_AS(sift::coupling::read_case_text(text, "own.toml"), ConfigError);
    CHECK_NOTHROW(sift::coupling::read_foreign_case_text(text, "io.toml"));
  }
  // The scene's own rules still hold.
  CHECK_THROWS_AS(sift::coupling::read_foreign_case_text("[dem]\nwidth = 1.0\n", "io.toml"),
                  ConfigError);
}

TEST_CASE("sift run's PDE is bounded by what the case fixes, not by sift pde's defaults", "[case]") {
  // Only D fixed: sift run's q comes from the DEM, so sift pde's default q = 1 is no part of the
  // bound (it refused this, naming pde.diffusivity and asking for a smaller D than 0).
  const std::string quick = "[dem]\nn_small = 300\nsize_ratio = 2.0\nlength = 10.0\nwidth = 5.0\n"
                            "contact_time = 0.02\nt_end = 300.0\n";
  CHECK_NOTHROW(read_case_text(quick + "[pde]\ndiffusivity = 0.0\ncells = 20000\n", "d.toml"));
  // q fixed: bounded over dem.t_end (6e10 cells x steps at q = 1e5).
  CHECK_THROWS_AS(read_case_text(quick + "[pde]\nq = 1e5\n", "q.toml"), ConfigError);
  CHECK_NOTHROW(read_case_text(quick + "[pde]\nq = 0.05\n", "q.toml"));
}

// A bound on a product of keys names the one that made it large: with pde.q and pde.depth both
// set, 1e12 transits of the layer come from the depth of 1e-12 (it named q, the first listed);
// and from q where q is the outlier.
TEST_CASE("a PDE work bound names the factor that is off", "[case]") {
  auto refused_key = [](const std::vector<std::string>& sets) {
    try {
      read_case_text("[pde]\nt_end = 1.0\n", "p.toml", sets);
    } catch (const ConfigError& e) {
      return e.key();
    }
    return std::string("(accepted)");
  };
  CHECK(refused_key({"pde.q=1", "pde.depth=1e-12"}) == "pde.depth");
  CHECK(refused_key({"pde.depth=1", "pde.q=1e12"}) == "pde.q");
  CHECK(refused_key({"pde.depth=1e-3", "pde.diffusivity=1e12"}) == "pde.diffusivity");
  CHECK(refused_key({"pde.diffusivity=1", "pde.depth=1e-6"}) == "pde.depth");
}
