// The analysis steps on synthetic input whose answer is known by hand: the flow state and t_e
// from a velocity history, the pooled q routes and their jackknife errors, the straight-line fit
// of the centre-of-mass route, and the verdict's thresholds.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "sift/coupling/pipeline/flow_state.hpp"
#include "sift/coupling/pipeline/q_routes.hpp"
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
  CHECK(classify_flow({1, 1, 1}).state == FlowState::arrested);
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
  fails_with({0.10, 0.05, -0.1, -0.1}, "did not rise");
  v.require_rise = false;
  CHECK(judge({0.10, 0.05, -0.1, -0.1}, v).pass);
  // Several failures are all named.
  const Verdict both = judge({0.2, 0.2, 1.0, 1.0}, VerifyParams{});
  CHECK(both.reason.find("l1_max") != std::string::npos);
  CHECK(both.reason.find("com_max") != std::string::npos);
}
