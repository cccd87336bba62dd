// The fits recover B, B_kin, c and q from synthetic profiles built from the model itself:
//   f^l = phi^l + B phi^s phi^l,  w^l - w = q phi^s,  w^s - w = -q phi^l,
//   beta^l_z = sigma_zz df^l/dz - c rho^l (w^l - w),  q = B g cos(theta) / c,
// exactly without noise and within their stated standard errors with it.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "sift/fit/segregation_fit.hpp"

namespace cg = sift::cg;
namespace fit = sift::fit;

namespace {

struct Model {
  double B = 0.3, B_kin = -0.4, c = 2.0, h = 12.0, rho0 = 1.1;
  double g_normal = std::cos(25.0 * M_PI / 180.0);
  double q() const { return B * g_normal / c; }
  double phi_l(double z) const { return 0.5 + 0.4 * std::tanh((z - 0.5 * h) / 2.0); }
  double dphi_l(double z) const {
    const double t = std::tanh((z - 0.5 * h) / 2.0);
    return 0.4 * (1 - t * t) / 2.0;
  }
};

// Fields of the model on [-2, h + 2] with spacing dz; `noise` adds i.i.d. Gaussian errors of that
// relative size to the large-particle stresses and the interaction force.
cg::CgFields synthetic(const Model& m, double dz, double noise = 0.0, unsigned seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const int nz = static_cast<int>(std::lround((m.h + 4) / dz)) + 1;
  cg::CgFields f;
  f.z.resize(nz);
  for (auto* p : {&f.mixture, &f.part[0], &f.part[1]}) p->resize(nz);
  f.diffusive_stress.assign(9 * nz, 0.0);
  for (int k = 0; k < nz; ++k) {
    const double z = -2 + k * dz;
    f.z[k] = z;
    if (z < -1e-12 || z > m.h + 1e-12) continue;
    const double pl = m.phi_l(z), ps = 1 - pl;
    const double sigma = m.g_normal * m.rho0 * (m.h - z);
    const double fl = pl + m.B * ps * pl;
    const double fkl = pl + m.B_kin * ps * pl;
    const double dfl = (1 + m.B * (1 - 2 * pl)) * m.dphi_l(z);
    const double kin = 0.1 * sigma;
    const double sl = fl * sigma * (1 + noise * gauss(rng));
    const double kl = fkl * kin * (1 + noise * gauss(rng));
    f.mixture.rho[k] = m.rho0;
    f.part[0].rho[k] = m.rho0 * ps;
    f.part[1].rho[k] = m.rho0 * pl;
    f.part[1].phi[k] = pl;
    f.part[0].phi[k] = ps;
    f.mixture.phi[k] = 1;
    f.mixture.velocity[3 * k + 0] = 3.0 * std::sqrt(std::max(z, 0.0) / m.h);
    f.part[1].velocity[3 * k + 2] = m.q() * ps;
    f.part[0].velocity[3 * k + 2] = -m.q() * pl;
    f.mixture.stress[9 * k + 8] = sigma;
    f.part[1].stress[9 * k + 8] = sl;
    f.part[0].stress[9 * k + 8] = sigma - sl;
    f.part[1].kinetic_stress[9 * k + 8] = kl;
    f.part[0].kinetic_stress[9 * k + 8] = kin - kl;
    const double beta_l = sigma * dfl - m.c * m.rho0 * pl * (m.q() * ps) +
                          noise * sigma * 0.05 * gauss(rng);
    f.part[1].beta[3 * k + 2] = beta_l;
    f.part[0].beta[3 * k + 2] = -beta_l;
  }
  return f;
}

cg::CgFields average(const std::vector<cg::CgFields>& blocks) {
  cg::CgFields mean = blocks.front();
  auto& parts = mean;
  std::vector<std::vector<double>*> dst;
  cg::for_each_field_mut(parts, [&](std::vector<double>& v) { dst.push_back(&v); });
  for (auto* v : dst) std::fill(v->begin(), v->end(), 0.0);
  for (const auto& b : blocks) {
    auto copy = b;
    std::size_t n = 0;
    cg::for_each_field_mut(copy, [&](std::vector<double>& v) {
      for (std::size_t i = 0; i < v.size(); ++i) (*dst[n])[i] += v[i] / blocks.size();
      ++n;
    });
  }
  return mean;
}

}  // namespace

TEST_CASE("flow depth from the cumulative pressure", "[fit]") {
  Model m;
  const double dz = 0.01;
  const auto f = synthetic(m, dz);
  const auto d = fit::flow_depth(f.z, f.mixture.rho, 0.02);
  // P(z) = rho0 (h - z): z_b = kappa h, z_s = (1 - kappa) h, to the grid's resolution
  CHECK(d.z_b == Approx(0.02 * m.h).margin(dz));
  CHECK(d.z_s == Approx(0.98 * m.h).margin(dz));
}

TEST_CASE("noise-free model profiles give back B, B_kin, c and q", "[fit]") {
  Model m;
  for (double dz : {0.05, 0.025}) {
    INFO("dz = " << dz);
    const auto r = fit::fit_fields(synthetic(m, dz), m.g_normal);
    // phi-space and least-squares estimates are exact for the model (same quadrature weights)
    CHECK(r.B == Approx(m.B).epsilon(1e-10));
    CHECK(r.B_ls == Approx(m.B).epsilon(1e-10));
    CHECK(r.B_kin == Approx(m.B_kin).epsilon(1e-10));
    CHECK(r.B_kin_ls == Approx(m.B_kin).epsilon(1e-10));
    // c uses a finite-difference df/dz: second order in dz
    CHECK(r.c_l == Approx(m.c).epsilon(20 * dz * dz));
    CHECK(r.c_s == Approx(r.c_l).epsilon(1e-12));
    CHECK(r.q == Approx(m.q()).epsilon(20 * dz * dz));
    // w^l - w = q phi^s averaged over the large particles' mass
    CHECK(r.w_rel > 0);
  }
}

TEST_CASE("noisy blocks: every estimator within its stated uncertainty", "[fit]") {
  Model m;
  for (unsigned seed : {11u, 12u, 13u}) {
    std::vector<cg::CgFields> blocks;
    for (int b = 0; b < 10; ++b) blocks.push_back(synthetic(m, 0.05, 0.02, seed * 100 + b));
    const auto mean = average(blocks);
    const auto w = fit::fit_window(0, 1, 100, mean, blocks, m.g_normal);
    INFO("seed " << seed << ": B = " << w.value.B << " +- " << w.se.B << ", c = " << w.value.c_l
                 << " +- " << w.se.c_l << ", q = " << w.value.q << " +- " << w.se.q);
    for (auto [est, se, truth] : {std::tuple{w.value.B, w.se.B, m.B},
                                  std::tuple{w.value.B_ls, w.se.B_ls, m.B},
                                  std::tuple{w.value.B_kin, w.se.B_kin, m.B_kin},
                                  std::tuple{w.value.B_kin_ls, w.se.B_kin_ls, m.B_kin},
                                  std::tuple{w.value.c_l, w.se.c_l, m.c},
                                  std::tuple{w.value.q, w.se.q, m.q()}}) {
      CHECK(se > 0);
      CHECK(std::abs(est - truth) <= 3 * se);
      CHECK(se < 0.2 * std::abs(truth));  // and the uncertainty is informative
    }
  }
}
