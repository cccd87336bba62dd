// Monodisperse chute flow on a rough base (Silbert et al., PRE 64 (2001) 051302): at theta = 24
// deg, mu = 0.5, r_c = 0.88, t_c = 0.005 a layer about 20 d deep reaches a steady flow with bulk
// volume fraction 0.55-0.60 and the Bagnold velocity profile u_s - u(z) ~ (h - z)^{3/2}.
#include "dem/dem_test_util.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

using namespace sift::dem;

namespace {

// z-binned profiles of one snapshot: exact sphere-slab volume per bin (solid fraction) and the
// mean downslope velocity of the centres in the bin.
struct Profile {
  double dz = 0.5;
  std::vector<double> phi, u_sum, count;
  explicit Profile(int nbins) : phi(nbins, 0.0), u_sum(nbins, 0.0), count(nbins, 0.0) {}

  void add(const Engine& e) {
    const auto x = e.positions();
    const auto v = e.velocities();
    const auto a = e.radii();
    const auto sp = e.species();
    const double area = e.length() * e.width();
    const int nb = static_cast<int>(phi.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
      if (sp[k] == 2) continue;
      const double zc = x[k].z(), r = a[k];
      // Volume of the sphere between z1 and z2: pi [r^2 s - s^3/3] evaluated at s = z - zc.
      auto cap = [&](double s) {
        s = std::clamp(s, -r, r);
        return M_PI * (r * r * s - s * s * s / 3.0);
      };
      for (int b = std::max(0, int((zc - r) / dz)); b <= std::min(nb - 1, int((zc + r) / dz)); ++b)
        phi[b] += (cap((b + 1) * dz - zc) - cap(b * dz - zc)) / (area * dz);
      const int b = int(zc / dz);
      if (b >= 0 && b < nb) {
        u_sum[b] += v[k].x();
        count[b] += 1.0;
      }
    }
  }
};

// One realisation: two steady windows after t = 200, the second profiled.
struct SilbertRun {
  std::vector<double> u_windows;
  double bulk = 0, h = 0, alpha = 0;
  long long rebuilds = 0;
};

SilbertRun run_silbert(std::uint64_t seed) {
  DemParams p;
  // As cheap as the physics allows: a 10 x 5 periodic base (Silbert used 20 x 10; the flow is
  // uniform in x and y, so the box only needs to hold the contact network), 20 d deep at
  // phi ~ 0.58, and dt = t_c/10 (the largest step the engine accepts; the Bagnold rheology does
  // not depend on resolving the collision finer). Steady flow takes t ~ 150-200 to develop: one
  // realisation (seed 4 after the cell order changed, 2026-12-17) still accelerated by 5%
  // between t = 150-170 and 170-190, and was steady to 0.2% from t = 200.
  p.n_small = 1108;
  p.n_large = 0;
  p.size_ratio = 1.0;
  p.length = 10.0;
  p.width = 5.0;
  p.angle_deg = 24.0;
  p.friction = 0.5;
  p.restitution = 0.88;
  p.contact_time = 0.005;
  p.tangential_damping_ratio = 0.0;  // Silbert et al.: gamma_t = 0
  p.time_step = p.contact_time / 10.0;
  p.fill_fraction = 0.35;
  p.threads = 1;  // ctest may run tests side by side on the 2 CI cores
  p.seed = seed;
  Engine e(p);

  auto mean_u = [&] {
    double s = 0;
    int n = 0;
    const auto v = e.velocities();
    const auto sp = e.species();
    for (std::size_t k = 0; k < v.size(); ++k)
      if (sp[k] != 2) s += v[k].x(), ++n;
    return s / n;
  };

  const double t_settle = 200.0, t_window = 20.0, sample = 0.5;
  const long long steps_per_sample = std::llround(sample / p.time_step);
  e.advance(std::llround(t_settle / p.time_step));
  // Two consecutive windows: the flow is steady if the mean velocity changes little.
  std::vector<double> u_windows;
  Profile prof(80);
  for (int w = 0; w < 2; ++w) {
    double u = 0;
    int n = 0;
    for (double t = 0; t < t_window - 1e-9; t += sample) {
      e.advance(steps_per_sample);
      u += mean_u(), ++n;
      if (w == 1) prof.add(e);
    }
    u_windows.push_back(u / n);
  }
  const int samples = static_cast<int>(t_window / sample);
  for (auto& f : prof.phi) f /= samples;

  // Flow height: where the solid fraction falls below half its bulk value.
  double bulk = 0;
  int nbulk = 0;
  for (int b = int(4.0 / prof.dz); b < int(14.0 / prof.dz); ++b) bulk += prof.phi[b], ++nbulk;
  bulk /= nbulk;
  double h = 0;
  for (int b = int(4.0 / prof.dz); b < int(prof.phi.size()); ++b)
    if (prof.phi[b] < 0.5 * bulk) {
      h = b * prof.dz;
      break;
    }

  // Fit u = c0 - c1 (h - z)^alpha over the bulk (3 d clear of base and surface): linear least
  // squares in (c0, c1) for each alpha on a fine grid, keep the best.
  std::vector<double> z, u;
  for (int b = 0; b < int(prof.phi.size()); ++b) {
    const double zc = (b + 0.5) * prof.dz;
    if (zc > 3.0 && zc < h - 3.0 && prof.count[b] > 0) {
      z.push_back(zc);
      u.push_back(prof.u_sum[b] / prof.count[b]);
    }
  }
  double best_alpha = 0, best_res = HUGE_VAL;
  for (double alpha = 0.5; alpha <= 3.0; alpha += 0.005) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = static_cast<double>(z.size());
    for (std::size_t k = 0; k < z.size(); ++k) {
      const double xk = std::pow(h - z[k], alpha);
      sx += xk, sy += u[k], sxx += xk * xk, sxy += xk * u[k];
    }
    const double c1 = (n * sxy - sx * sy) / (n * sxx - sx * sx), c0 = (sy - c1 * sx) / n;
    double res = 0;
    for (std::size_t k = 0; k < z.size(); ++k) res += std::pow(u[k] - c0 - c1 * std::pow(h - z[k], alpha), 2);
    if (res < best_res) best_res = res, best_alpha = alpha;
  }

  SilbertRun r;
  r.u_windows = u_windows;
  r.bulk = bulk;
  r.h = h;
  r.alpha = best_alpha;
  r.rebuilds = e.rebuild_count();
  return r;
}

}  // namespace

// Three realisations. Each must flow steadily at the bulk volume fraction; the Bagnold exponent
// is judged on their median, because a monodisperse layer on a small box can partly order: one
// realisation in seven measured gave 1.21 where the others gave 1.45-1.53 (2026-12-16; an
// all-pairs check of 1.8 million contacts over its first 95 time units found every one in the
// neighbour list, so it is the flow, not the engine).
TEST_CASE("Silbert chute: steady Bagnold flow with bulk volume fraction 0.55-0.60",
          "[dem][chute][slow]") {
  std::vector<double> alphas;
  for (std::uint64_t seed : {3, 4, 5}) {
    const SilbertRun r = run_silbert(seed);
    INFO("seed " << seed << ": mean u over windows " << r.u_windows[0] << ", " << r.u_windows[1]
                 << "; bulk phi " << r.bulk << "; h " << r.h << "; fitted exponent " << r.alpha
                 << "; rebuilds " << r.rebuilds);
    CHECK(r.u_windows[1] > 1.0);  // it flows
    CHECK(std::fabs(r.u_windows[1] - r.u_windows[0]) < 0.05 * r.u_windows[1]);
    CHECK(r.bulk > 0.55);
    CHECK(r.bulk < 0.60);
    CHECK(r.h > 15.0);
    alphas.push_back(r.alpha);
    WARN("Silbert chute, seed " << seed << ": bulk phi " << r.bulk << ", h " << r.h
                                << ", Bagnold exponent " << r.alpha << ", mean u " << r.u_windows[1]);
  }
  std::sort(alphas.begin(), alphas.end());
  CHECK(alphas[1] == Approx(1.5).margin(0.2));
}
