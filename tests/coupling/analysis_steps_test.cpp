// The analysis steps on synthetic input whose answer is known: the flow state and t_e from a
// velocity history, the pooled q routes and their jackknife errors, the straight-line fit of the
// centre-of-mass route, the profile measures, the PDE fit on a history the PDE made with known q
// and D, the seeded comparison, and the verdict's thresholds.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/pipeline/flow_state.hpp"
#include "sift/coupling/pipeline/pde_fit.hpp"
#include "sift/coupling/pipeline/profile_measures.hpp"
#include "sift/coupling/pipeline/q_routes.hpp"
#include "sift/coupling/pipeline/seeded_comparison.hpp"
#include "sift/coupling/pipeline/seeded_pde.hpp"
#include "sift/coupling/pipeline/verdict.hpp"

using namespace sift::coupling;

TEST_CASE("flow state: steady with t_e at 90% of the final speed, accelerating, arrested",
          "[pipeline]") {
  // u_k = 2 (1 - exp(-k/2)): 90% of the final mean speed first at the k where exp(-k/2) < 0.1
  // (the last quarter's mean is within 0.1% of 2): k = 5 (exp(-2.5) = 0.082; k = 4: 0.135).
  std::vector<double> u;
  for (int k = 0; k < 40; ++k) u.push_back(2.0 * (1.0 - std::exp(-k / 2.0)));
  const FlowStateResult steady = classify_flow(u);
  CHECK(steady.state == FlowState::steady);
  CHECK(steady.equilibrated == 5);

  // Still rising: the last quarter 7.5% above the quarter before (more than 5%).
  std::vector<double> rising;
  for (int k = 0; k < 8; ++k) rising.push_back(1.0 + 0.05 * k);
  const FlowStateResult acc = classify_flow(rising);
  CHECK(acc.state == FlowState::accelerating);
  CHECK(acc.equilibrated == -1);

  // Stopped: the last quarter below 0.05 sqrt(g d_s).
  const FlowStateResult arrested = classify_flow({1.0, 0.5, 0.2, 0.04, 0.01, 0.01, 0.0, 0.0});
  CHECK(arrested.state == FlowState::arrested);

  // Too few windows to judge, and a flow that equilibrates in the last two windows.
  CHECK(classify_flow({1, 1, 1}).state == FlowState::too_short);
  // An SI case's reason names m/s: the final 2 sqrt(g d_s) at d_s = 0.6 mm is 0.153 m/s.
  const Units si{true, 0.6e-3, 2400.0, 9.81};
  CHECK(classify_flow(u, si).reason.find("mean velocity 0.153 m/s") != std::string::npos);
  // Five windows: the last against the one before is flat, but t_e is window 3 of 5.
  const FlowStateResult late = classify_flow({0.1, 0.1, 0.1, 1.0, 1.0});
  CHECK(late.state == FlowState::accelerating);
  CHECK(late.reason.find("too late") != std::string::npos);
  CHECK(late.equilibrated == -1);
}

TEST_CASE("pooled q routes: ratios of sums, and the jackknife of a mean is its standard error",
          "[pipeline]") {
  // B_den = c_den = phi_s_large = 1 in every window, c constant: pooled B is the mean of B_num,
  // q_eq9 = mean(B_num) g / c, and the jackknife of a mean is exactly sd / sqrt(m).
  const double g = 0.9, c = 2.0;
  const std::vector<double> B = {0.10, 0.14, 0.08, 0.12, 0.11};
  const std::vector<double> w = {0.010, 0.013, 0.009, 0.012, 0.011};
  std::vector<sift::fit::SegregationFit> fits(B.size());
  std::vector<const sift::fit::SegregationFit*> use;
  for (std::size_t k = 0; k < B.size(); ++k) {
    fits[k].B_num = B[k];
    fits[k].B_den = 1.0;
    fits[k].c_num = c;
    fits[k].c_den = 1.0;
    fits[k].w_rel = w[k];
    fits[k].phi_s_large = 1.0;
    use.push_back(&fits[k]);
  }
  auto mean_and_se = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x / v.size();
    double ss = 0;
    for (double x : v) ss += (x - m) * (x - m);
    return std::pair{m, std::sqrt(ss / (v.size() - 1) / v.size())};
  };
  const auto [B_mean, B_se] = mean_and_se(B);
  const auto [w_mean, w_se] = mean_and_se(w);
  const PooledQ q = pooled_q(use, g);
  CHECK(q.B == Approx(B_mean).epsilon(1e-14));
  CHECK(q.c == Approx(c).epsilon(1e-14));
  CHECK(q.q_eq9 == Approx(B_mean * g / c).epsilon(1e-14));
  CHECK(q.q_eq9_se == Approx(B_se * g / c).epsilon(1e-12));
  CHECK(q.q_wrel == Approx(w_mean).epsilon(1e-14));
  CHECK(q.q_wrel_se == Approx(w_se).epsilon(1e-12));

  // Unequal weights: pooled B is sum B_num / sum B_den, not the mean of the ratios.
  fits[0].B_den = 3.0;
  CHECK(pooled_q(use, g).B == Approx((0.10 + 0.14 + 0.08 + 0.12 + 0.11) / 7.0).epsilon(1e-14));
  // Two windows: values but no jackknife; none: nothing.
  use.resize(2);
  CHECK(std::isfinite(pooled_q(use, g).q_eq9));
  CHECK(std::isnan(pooled_q(use, g).q_eq9_se));
  CHECK(std::isnan(pooled_q({}, g).q_eq9));
}

TEST_CASE("centre-of-mass route: least-squares line and its slope error, by hand", "[pipeline]") {
  // (0, 0), (1, 1), (2, 3): slope 3/2, intercept -1/6, residuals 1/6, -1/3, 1/6, SSR = 1/6,
  // s^2 = SSR / (n - 2) = 1/6, sum (t - 1)^2 = 2, so se = sqrt(1/12).
  const LineFit f = fit_line({0, 1, 2}, {0, 1, 3});
  CHECK(f.slope == Approx(1.5).epsilon(1e-14));
  CHECK(f.slope_se == Approx(std::sqrt(1.0 / 12.0)).epsilon(1e-12));
  // On an exact line the error is zero; two points give a slope but no error; one gives nothing.
  const LineFit exact = fit_line({1, 2, 3, 4}, {0.5, 0.8, 1.1, 1.4});
  CHECK(exact.slope == Approx(0.3).epsilon(1e-13));
  CHECK(exact.slope_se == Approx(0.0).margin(1e-14));
  CHECK(fit_line({1, 2}, {1, 3}).slope == Approx(2.0));
  CHECK(std::isnan(fit_line({1, 2}, {1, 3}).slope_se));
  CHECK(std::isnan(fit_line({1}, {1}).slope));
}

TEST_CASE("verdict: each [verify] threshold fails on its own, and all met pass", "[pipeline]") {
  VerifyParams v;  // l1_max 0.15, com_max 0.1, rise_max 0.5, require_rise
  const ComparisonMeasures good{0.10, 0.05, 1.0, 1.2};
  CHECK(judge(good, v).pass);
  auto fails_with = [&](ComparisonMeasures m, const char* text) {
    const Verdict r = judge(m, v);
    INFO(r.reason);
    CHECK_FALSE(r.pass);
    CHECK(r.reason.find(text) != std::string::npos);
  };
  fails_with({0.16, 0.05, 1.0, 1.2}, "verify.l1_max");
  fails_with({0.10, 0.11, 1.0, 1.2}, "verify.com_max");
  fails_with({0.10, 0.05, 1.0, 1.6}, "verify.rise_max");   // 60% off
  // An SI case names the rises in metres (d_s = 0.6 mm: 1 and 1.6 d_s).
  const Units si{true, 0.6e-3, 2400.0, 9.81};
  CHECK(judge({0.10, 0.05, 1.0, 1.6}, v, si).reason.find("rise 0.00096 m (PDE) against 0.0006 m (DEM)") !=
        std::string::npos);
  fails_with({0.10, 0.05, -0.1, -0.1}, "did not rise");
  v.require_rise = false;
  CHECK(judge({0.10, 0.05, -0.1, -0.1}, v).pass);
  // Several failures are all named.
  const Verdict both = judge({0.2, 0.2, 1.0, 1.0}, VerifyParams{});
  CHECK(both.reason.find("l1_max") != std::string::npos);
  CHECK(both.reason.find("com_max") != std::string::npos);
}

TEST_CASE("profile measures: segregation index, centre of mass and time to 90%, by hand",
          "[pipeline]") {
  // Large on top of small in four cells: centres of mass at 3/4 and 1/4 of h, S = 1.
  const std::vector<double> layered{0, 0, 1, 1}, mixed{0.25, 0.25, 0.25, 0.25};
  CHECK(segregation_index(layered) == Approx(1.0).epsilon(1e-15));
  CHECK(segregation_index(mixed) == Approx(0.0).margin(1e-15));
  CHECK(segregation_index(std::vector<double>{1, 1, 1, 1}) == 0.0);  // one species
  // Cell centres of [0, 2] at 0.25, 0.75, 1.25, 1.75.
  CHECK(centre_of_mass(layered, 2.0) == Approx(1.5).epsilon(1e-15));
  CHECK(centre_of_mass(mixed, 2.0) == Approx(1.0).epsilon(1e-15));
  CHECK(std::isnan(centre_of_mass(std::vector<double>{0, 0}, 2.0)));
  // 90% of 1 between S = 0.5 at t = 1 and S = 1 at t = 2: t = 1.8; never reached: NaN.
  CHECK(time_to_90({0, 1, 2}, {0, 0.5, 1}, 1.0) == Approx(1.8).epsilon(1e-14));
  CHECK(std::isnan(time_to_90({0, 1, 2}, {0, 0.5, 0.8}, 1.0)));
  CHECK(mean_of(std::vector<double>{1, 2, 6}) == Approx(3.0));
  CHECK(std::isnan(mean_of(std::vector<double>{})));
}

namespace {

// A case whose [pde] numerics are the defaults (the analysis reads only those).
Case pde_case() { return read_case_text("[dem]\nangle = 25.0\n", "pde-fit-test"); }

// The history a PDE with q, D makes from a homogeneous phi_l = 0.25 in a flow of depth h,
// sampled at `times` on compare_cells cells, one row after another.
std::vector<double> pde_history(const Case& c, double q, double D, double h,
                                const std::vector<double>& times) {
  const std::vector<double> phi0(compare_cells, 0.25);
  return pde_rows(sift::continuum::solve(seeded_pde(c, q, D, h, phi0, times)), compare_cells);
}

}  // namespace

TEST_CASE("PDE fit: recovers the q and D of a history the PDE made, from a start 2x off",
          "[pipeline]") {
  const Case c = pde_case();
  const double h = 10.0;
  const std::vector<double> phi0(compare_cells, 0.25);
  // Peclet number q h / D = 25 both times; q = 1 puts ln q at 0, where a difference step
  // proportional to |ln q| would vanish.
  for (const double q : {0.05, 1.0}) {
    const double D = q * h / 25.0;
    INFO("q = " << q);
    std::vector<double> times;
    for (int k = 1; k <= 10; ++k) times.push_back(0.1 * k * h / q);  // to t = h / q
    const std::vector<double> target = pde_history(c, q, D, h, times);
    const PdeFit fit = fit_pde(c, h, phi0, times, target, 0.5 * q);
    CHECK(fit.converged);
    CHECK(fit.q == Approx(q).epsilon(1e-4));
    CHECK(fit.D == Approx(D).epsilon(1e-3));
    // A history without noise has (almost) no scatter to turn into an error.
    CHECK(fit.q_se < 1e-3 * q);
  }
  // Too little data: nothing fitted.
  CHECK(std::isnan(fit_pde(c, h, phi0, {20.0}, {0.25}, 0.05).q));
}

TEST_CASE("PDE fit: a start that barely moves the PDE (q0 up to 1000x too small) or 10x too "
          "large still finds q and D, in a bounded number of solves", "[pipeline]") {
  // The quick case's eq. 9 route gave q0 = 5e-4 where q ~ 0.02: unbounded, the first step went
  // to q ~ 1e8 and the fit spent 9 minutes retrying it.
  const Case c = pde_case();
  const double h = 10.0, q = 0.05, D = q * h / 25.0;
  const std::vector<double> phi0(compare_cells, 0.25);
  std::vector<double> times;
  for (int k = 1; k <= 10; ++k) times.push_back(0.1 * k * h / q);
  const std::vector<double> target = pde_history(c, q, D, h, times);
  for (const double q0 : {1e-2 * q, 1e-3 * q, 10 * q}) {
    INFO("q0 = " << q0);
    const PdeFit fit = fit_pde(c, h, phi0, times, target, q0);
    CHECK(fit.converged);
    CHECK_FALSE(fit.at_bound);
    CHECK(fit.q == Approx(q).epsilon(1e-3));
    CHECK(fit.D == Approx(D).epsilon(1e-2));
    CHECK(fit.pde_solves <= 5 * 40);  // GSL's iterations, each a residual and a Jacobian
  }
  // (A start 100x too large lands where q and D both equilibrate the depth within the first
  // interval: the history is then its steady state, flat in q and D. The analysis starts from
  // the best-determined route.)

  // A history that stays mixed: a q that moves the depth by less than 1% in the whole history.
  const std::vector<double> mixed(target.size(), 0.25);
  const PdeFit none = fit_pde(c, h, phi0, times, mixed, q);
  CHECK(none.q * times.back() / h < 0.01);
  CHECK(none.pde_solves <= 5 * 40);
}

TEST_CASE("seeded comparison: the PDE's own history agrees with it, a history that stays mixed "
          "does not rise", "[pipeline]") {
  const Case c = pde_case();
  const double q = 0.05, D = 0.02, h = 10.0, t_e = 3.0;
  std::vector<double> t{t_e}, times;
  for (int k = 1; k <= 10; ++k) {
    times.push_back(20.0 * k);
    t.push_back(t_e + 20.0 * k);
  }
  const std::vector<double> rows = pde_history(c, q, D, h, times);
  std::vector<std::vector<double>> made{std::vector<double>(compare_cells, 0.25)}, mixed = made;
  for (std::size_t k = 0; k < times.size(); ++k) {
    made.emplace_back(rows.begin() + k * compare_cells, rows.begin() + (k + 1) * compare_cells);
    mixed.push_back(made.front());
  }
  const double S_ref = segregation_index(made.back());
  const Comparison same = compare_seeded(c, q, D, h, t, made, S_ref);
  REQUIRE(same.l1.size() == t.size());
  CHECK(same.mean_l1 == Approx(0.0).margin(1e-12));
  CHECK(same.max_com_error == Approx(0.0).margin(1e-12));
  CHECK(same.rise_pde == Approx(same.rise_dem).epsilon(1e-12));
  CHECK(same.rise_pde > 0.05 * h);  // the large particles rise
  CHECK(same.t90_pde == Approx(time_to_90(t, [&] {
          std::vector<double> S;
          for (const auto& p : made) S.push_back(segregation_index(p));
          return S;
        }(), S_ref)).epsilon(1e-12));
  REQUIRE(same.z.size() == static_cast<std::size_t>(compare_cells));
  CHECK(same.z.front() == Approx(0.5 * h / compare_cells));

  // A DEM that stays mixed: its centre of mass stays at h/2, the PDE's rises, L1 grows.
  const Comparison off = compare_seeded(c, q, D, h, t, mixed, S_ref);
  for (double z : off.com_dem) CHECK(z == Approx(0.5 * h).epsilon(1e-12));
  CHECK(off.rise_dem == Approx(0.0).margin(1e-12));
  CHECK(off.rise_pde == Approx(same.rise_pde).epsilon(1e-12));
  CHECK(off.mean_l1 > 0.05);
  CHECK(off.max_com_error == Approx(same.rise_pde / h).epsilon(1e-9));
}

TEST_CASE("seeded comparison: the case fixes q, D, depth and the initial state where it gives "
          "them", "[pipeline]") {
  // DESIGN §6: in sift run they come from the DEM unless the case gives them.
  CHECK_FALSE(pde_fixed_by_case(pde_case()).q);
  CHECK_FALSE(pde_fixed_by_case(pde_case()).h);
  const Case c = read_case_text(
      "[pde]\nq = 0.05\ndiffusivity = 0.0\ndepth = 20.0\n[pde.initial]\nphi_large = 0.25\n", "fixed");
  const CaseFixes f = pde_fixed_by_case(c);
  CHECK((f.q && f.D && f.h && f.initial));
  // The DEM: depth 10, phi_l = 0.6 throughout (it does not segregate at all).
  const double h_dem = 10.0, t_e = 3.0, t = 20.0;
  const std::vector<std::vector<double>> dem(2, std::vector<double>(compare_cells, 0.6));
  const Comparison cmp = compare_seeded(c, c.pde.q, c.pde.D, h_dem, {t_e, t_e + t}, dem, 0.1);
  CHECK(cmp.pde_params.h == 20.0);
  CHECK(cmp.h == h_dem);
  CHECK(cmp.com_dem.front() == Approx(0.5 * h_dem));
  CHECK(cmp.com_pde.front() == Approx(0.5 * h_dem));  // the case's uniform start, at z/h = 1/2
  // Hyperbolic theory from a homogeneous phi_0 (D = 0): the mixed layer thins as h - q t, so
  // d zbar_l/dt = q (1 - phi_0)(1 - q t / h): a rise of q (1 - phi_0)(t - q t^2 / (2 h)) on the
  // PDE's depth h = 20, which the comparison states on the DEM's depth (z/h alike).
  const double phi0 = 0.25, q = 0.05, h = 20.0;
  const double rise = q * (1 - phi0) * (t - q * t * t / (2 * h));  // 0.731
  CHECK(cmp.rise_pde == Approx(rise * h_dem / h).epsilon(0.01));
  // (The DEM's start, 0.6, on the DEM's depth would rise 0.05 0.4 (20 - 0.05 400 / 20) = 0.38.)
  CHECK(cmp.max_com_error == Approx(cmp.rise_pde / h_dem).epsilon(1e-9));

  // A DEM that is the fixed PDE itself in z/h agrees with it in every measure, although the
  // depths differ (the rise compared in lengths of two depths failed this).
  const std::vector<std::vector<double>> same{sift::coupling::pde_row(cmp.pde_solution, 0, compare_cells),
                                              sift::coupling::pde_row(cmp.pde_solution, 1, compare_cells)};
  const Comparison agree = compare_seeded(c, c.pde.q, c.pde.D, h_dem, {t_e, t_e + t}, same, 0.1);
  CHECK(agree.mean_l1 == Approx(0.0).margin(1e-12));
  CHECK(agree.max_com_error == Approx(0.0).margin(1e-12));
  CHECK(agree.rise_pde == Approx(agree.rise_dem).epsilon(1e-12));
  const Verdict v = judge({agree.mean_l1, agree.max_com_error, agree.rise_dem, agree.rise_pde}, c.verify);
  CHECK(v.pass);
}

TEST_CASE("stored case texts from before sift run honoured [pde]: their [pde] values read back "
          "as not given", "[case]") {
  // What format_case wrote before: every default as a value, no marker line.
  const std::string old = "[dem]\nangle = 25.0\n\n[pde]\nq = 1.0\ndiffusivity = 0.0\ndepth = 1.0\n"
                          "cells = 200\nt_end = 1.0\n\n[pde.initial]\nkind = \"uniform\"\n"
                          "phi_large = 0.5\n";
  const std::string up = upgraded_case_text(old);
  CHECK(up.find("q = ") == std::string::npos);
  CHECK(up.find("depth = ") == std::string::npos);
  CHECK(up.find("kind = ") == std::string::npos);
  CHECK(up.find("cells = 200") != std::string::npos);  // handled where the run resumes
  CHECK(up.find("t_end = 1.0") != std::string::npos);
  CHECK(up.find("angle = 25.0") != std::string::npos);
  const Case c = read_case_text(up, "old");
  CHECK_FALSE(pde_fixed_by_case(c).q);
  CHECK_FALSE(pde_fixed_by_case(c).initial);
  // Today's texts carry the marker and keep what they give.
  const Case given = read_case_text("[pde]\nq = 0.3\n", "new");
  const std::string now = format_case(given);
  CHECK(now.starts_with(case_text_marker));
  CHECK(upgraded_case_text(now) == now);
  CHECK(pde_fixed_by_case(read_case_text(now, "back")).q);
  CHECK_FALSE(pde_fixed_by_case(read_case_text(now, "back")).h);
}

TEST_CASE("PDE fit: a noisy history converges alike on 100, 200 and 400 cells", "[pipeline]") {
  // A history like the quick case's (h = 11.1, q = 0.023, D = 0.0086, phi_l = 0.5 at t_e, 18
  // windows of 15) with a scatter of 0.01, as the DEM's profiles have. The fit ends where no
  // trial step lowers the cost while the gradient is not yet at GSL's tolerance (the solver's own
  // noise): the minimum to within the errors, on every grid. Before, 6 of these 12 fits were
  // reported unconverged (and the quick case itself on 200 cells, whose verdict's PDE lost D).
  const double h = 11.12, q = 0.023, D = 0.0086;
  const std::vector<double> phi0(compare_cells, 0.5);
  std::vector<double> times;
  for (int k = 1; k <= 18; ++k) times.push_back(15.0 * k);
  const std::vector<double> clean = pde_rows(
      sift::continuum::solve(seeded_pde(pde_case(), q, D, h, phi0, times)), compare_cells);
  for (int seed = 0; seed < 4; ++seed) {
    std::vector<double> target = clean;  // deterministic scatter of 0.01
    for (std::size_t i = 0; i < target.size(); ++i)
      target[i] += 0.01 * std::sin(12.9898 * i * (seed + 1) + 78.233 * (i % 7));
    for (const int cells : {100, 200, 400}) {
      INFO("seed " << seed << ", " << cells << " cells");
      const Case c = read_case_text("[pde]\ncells = " + std::to_string(cells) + "\n", "grid");
      const PdeFit fit = fit_pde(c, h, phi0, times, target, 0.5 * q);
      CHECK(fit.converged);
      CHECK(std::abs(fit.q - q) < 3 * fit.q_se + 2e-3 * q);  // 2e-3: the grids' own difference
      CHECK(std::abs(fit.D - D) < 3 * fit.D_se + 2e-2 * D);
    }
  }
}

TEST_CASE("PDE fit: converged means at the minimum, whichever way GSL stopped", "[pipeline]") {
  // Found in review: a start 30x too large stalled (no step lowered the cost) 1e-6 from the
  // minimum and was called unconverged; starts 0.1x and 60x on a plateau passed GSL's step test
  // at q 40x the truth, with errors 1000x q, and were called converged.
  const double h = 10.0, q = 0.05, D = 0.02;
  const std::vector<double> phi0(compare_cells, 0.25);
  std::vector<double> times;
  for (int k = 1; k <= 10; ++k) times.push_back(0.1 * k * h / q);
  std::vector<double> target = pde_history(pde_case(), q, D, h, times);
  for (std::size_t i = 0; i < target.size(); ++i)
    target[i] += 0.01 * std::sin(12.9898 * i + 78.233 * (i % 7));
  int converged = 0;
  for (const int cells : {100, 200, 400})
    for (const double q0 : {0.1 * q, 0.5 * q, 30 * q, 60 * q}) {
      INFO(cells << " cells, q0 = " << q0);
      const Case c = read_case_text("[pde]\ncells = " + std::to_string(cells) + "\n", "grid");
      const PdeFit fit = fit_pde(c, h, phi0, times, target, q0);
      if (!fit.converged) continue;
      ++converged;
      CHECK(fit.edm <= 0.01);
      CHECK(std::abs(fit.q - q) < 3 * fit.q_se + 2e-3 * q);
      CHECK(std::abs(fit.D - D) < 3 * fit.D_se + 2e-2 * D);
    }
  // The 100-cell fit from 30 q that stalled at the minimum is among them.
  const Case c100 = read_case_text("[pde]\ncells = 100\n", "grid");
  CHECK(fit_pde(c100, h, phi0, times, target, 30 * q).converged);
  CHECK(converged >= 6);
}
