// What `sift check` accepts, `sift run` can start (issue: check said "valid" for
// dem.fill_fraction = 0.5 and a 4.5 d_s box, then the engine refused them). For every
// precondition of the scene and the engine: a value just past it is refused by check with exit 2
// naming the key, the engine refuses the same parameters, and a value just inside it is accepted
// by check and starts the engine.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "cli/support/run_sift.hpp"
#include "sift/continuum/solve.hpp"
#include "sift/coupling/case/case_reader.hpp"
#include "sift/dem/engine.hpp"

namespace {

struct Rule {
  std::string key, bad, good;
};

sift::dem::DemParams with(const std::string& set) {
  // The quick case with one override, resolved by the case reader; the engine sees what run would.
  return sift::coupling::read_case(case_path("quick.toml"), {set}).dem;
}

}  // namespace

TEST_CASE("check and run agree on every scene and engine precondition", "[cli][check]") {
  // quick.toml: size ratio 2, skin 0.2: the box must exceed 2 (d_l + 2 skin) = 4.8.
  const Rule rules[] = {
      {"dem.fill_fraction", "0.5", "0.35"},
      {"dem.length", "4.8", "4.81"},
      {"dem.width", "4.5", "4.81"},
  };
  for (const auto& r : rules) {
    INFO(r.key);
    const auto bad = run_sift("check " + case_path("quick.toml") + " --set " + r.key + "=" + r.bad);
    INFO(bad.output);
    CHECK(bad.status == 2);
    CHECK(bad.output.find("key '" + r.key + "'") != std::string::npos);
    // The engine's own refusal of the same parameters (read past the check by hand).
    auto p = with(r.key + "=" + r.good);
    const double v = std::stod(r.bad);
    if (r.key == "dem.fill_fraction") p.fill_fraction = v;
    if (r.key == "dem.length") p.length = v;
    if (r.key == "dem.width") p.width = v;
    CHECK_THROWS_AS(sift::dem::Engine(p), std::invalid_argument);
    // Just inside: accepted and started.
    const auto good = run_sift("check " + case_path("quick.toml") + " --set " + r.key + "=" + r.good);
    CHECK(good.status == 0);
    CHECK_NOTHROW(sift::dem::Engine(with(r.key + "=" + r.good)));
  }
}

TEST_CASE("check and the PDE solver agree on the central4 scheme's preconditions", "[cli][check]") {
  const std::string q = case_path("quick.toml");
  const std::vector<std::string> central4 = {"pde.scheme=\"central4\"", "pde.diffusivity=0.01"};
  struct Bad {
    std::string set, key;
  } bad[] = {{"pde.integrator=\"arkode\"", "pde.integrator"},
             {"pde.diffusivity=0", "pde.diffusivity"},
             {"pde.cells=3", "pde.cells"}};
  for (const auto& b : bad) {
    const auto r = run_sift("check " + q + " --set " + central4[0] + " --set " + central4[1] +
                            " --set " + b.set);
    INFO(b.set << ": " << r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find("key '" + b.key + "'") != std::string::npos);
    // The solver's own refusal of the same parameters (read past the check by hand).
    sift::continuum::PdeParams p = sift::coupling::read_case(q, central4).pde;
    if (b.key == "pde.integrator") p.integrator = sift::continuum::Integrator::arkode;
    if (b.key == "pde.diffusivity") p.D = 0.0;
    if (b.key == "pde.cells") p.cells = 3;
    CHECK_THROWS_AS(sift::continuum::solve(p), std::invalid_argument);
  }
  // sift pde solves with pde.diffusivity, whose default is 0: refused unless given.
  const auto unset = run_sift("check " + q + " --set " + central4[0]);
  CHECK(unset.status == 2);
  CHECK(unset.output.find("key 'pde.diffusivity'") != std::string::npos);
  const auto good = run_sift("check " + q + " --set " + central4[0] + " --set " + central4[1]);
  CHECK(good.status == 0);
  CHECK_NOTHROW(sift::continuum::solve(sift::coupling::read_case(q, central4).pde));
}

TEST_CASE("check and the PDE solver agree that central fluxes need diffusion", "[cli][check]") {
  const std::string h = case_path("pde-homogeneous.toml");
  const std::string central = "pde.scheme=\"central\"";
  const auto r = run_sift("check " + h + " --set " + central + " --set pde.diffusivity=0");
  INFO(r.output);
  CHECK(r.status == 2);
  CHECK(r.output.find("key 'pde.diffusivity'") != std::string::npos);
  // The solver's own refusal (read past the check by hand): without it the solution left [0, 1]
  // by t = 1 and was NaN from t = 1.25, and sift pde wrote it with exit 0.
  sift::continuum::PdeParams p = sift::coupling::read_case(h, {central, "pde.diffusivity=0.01"}).pde;
  p.D = 0.0;
  CHECK_THROWS_AS(sift::continuum::solve(p), std::invalid_argument);
  CHECK(run_sift("check " + h + " --set " + central + " --set pde.diffusivity=0.01").status == 0);
}

TEST_CASE("check bounds the work and memory a case implies, and names the key that raises them",
          "[cli][check]") {
  const std::string q = case_path("quick.toml");
  struct Bad {
    std::string set, key, limit;
  } bad[] = {
      {"dem.time_step=\"tc/inf\"", "dem.time_step", "tc/N with a finite N"},
      {"dem.time_step=\"tc/1e308\"", "dem.time_step", "limits.max_particle_steps"},
      // The case gives time_step = "tc/50", but the key set here is the one to blame.
      {"dem.t_end=1e308", "dem.t_end", "limits.max_particle_steps"},
      {"dem.time_step=\"tc/1e-320\"", "dem.time_step", "not a finite step"},  // was: stod, exit 3
      {"cg.dz=1e-7", "cg.dz", "limits.max_profile_values"},
      {"dem.length=65536.5 --set dem.width=65536.5", "dem.length", "limits.max_particles"},
      {"dem.length=1e308", "dem.length", "limits.max_particles"},
  };
  for (const auto& b : bad) {
    const auto r = run_sift("check " + q + " --set " + b.set);
    INFO(b.set << ": " << r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find("key '" + b.key + "'") != std::string::npos);
    CHECK(r.output.find(b.limit) != std::string::npos);
  }
  // The bounds are keys: the quick case (about 3e8 particle-steps) is refused under a lower one.
  const auto low = run_sift("check " + q + " --set limits.max_particle_steps=1e8");
  CHECK(low.status == 2);
  CHECK(low.output.find("limits.max_particle_steps = 1e+08") != std::string::npos);
  CHECK(run_sift("check " + q).status == 0);
}
