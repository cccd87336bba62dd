// Time windows, block averaging and the on-the-fly accumulator.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>

#include "cg/cg_test_frames.hpp"
#include "sift/cg/accumulator.hpp"
#include "sift/error.hpp"
#include "sift/h5/h5.hpp"

using namespace sift::cg;
using sift::small, sift::large, sift::base;
using sift::cg::testing::random_frame;

namespace {

CgParams window_params() {
  CgParams p;
  p.width = 0.6;
  p.dz = 0.1;
  p.sample_interval = 0.01;
  p.windows = {0.0, 0.3, 0.1};  // [0, 0.1], [0.1, 0.2], [0.2, 0.3], [0.3, 0.4]
  p.steady_t0 = 0.15;
  p.steady_t1 = 0.35;
  p.blocks = 4;
  return p;
}

}  // namespace

TEST_CASE("cg windows: transient windows by start time, then the steady window", "[cg]") {
  CgParams p;
  p.windows = {0.0, 40.0, 1.0};
  p.steady_t0 = 60.0;
  p.steady_t1 = 100.0;
  const auto w = make_windows(p);
  REQUIRE(w.size() == 42);
  CHECK(w[0].t0 == 0.0);
  CHECK(w[0].t1 == 1.0);
  CHECK(w[40].t0 == 40.0);
  CHECK(w[40].t1 == 41.0);
  CHECK_FALSE(w[40].steady);
  CHECK(w[41].steady);
  CHECK(w[41].t0 == 60.0);
  CHECK(w[41].t1 == 100.0);
  p.windows = {5.0, 1.0, 1.0};  // stop < start: no transient windows
  p.steady_t1 = p.steady_t0;    // empty steady window: none
  CHECK(make_windows(p).empty());
}

TEST_CASE("cg accumulator: identical samples give the instantaneous fields with zero error",
          "[cg]") {
  const CgParams p = window_params();
  const Frame f0 = random_frame(21);
  const ProfileGrid g = make_grid(p, f0);
  const CgFields inst = coarse_grain(f0, p, g);
  CgAccumulator acc(p, g);
  for (int n = 0; n <= 40; ++n) {
    Frame f = f0;
    f.t = 0.01 * n;
    REQUIRE(acc.wants(f.t));
    acc.add(f);
  }
  const auto& r = acc.results();
  REQUIRE(r.size() == 5);
  CHECK(r[0].samples == 11);  // 0.00 ... 0.10, both ends
  CHECK(r[1].samples == 11);  // 0.10 ... 0.20: the boundary sample is in both windows
  CHECK(r[3].samples == 11);
  CHECK(r[4].samples == 21);  // steady [0.15, 0.35]
  CHECK(r[4].window.steady);
  CHECK(r[0].blocks_used == 4);
  const auto& m = r[4].mean;
  for (std::size_t k = 0; k < inst.nz(); ++k) {
    CHECK(m.mixture.rho[k] == Approx(inst.mixture.rho[k]).margin(1e-13));
    for (int q = 0; q < 9; ++q) {
      CHECK(m.part[large].contact_stress[9 * k + q] ==
            Approx(inst.part[large].contact_stress[9 * k + q]).margin(1e-12));
      CHECK(m.mixture.kinetic_stress[9 * k + q] ==
            Approx(inst.mixture.kinetic_stress[9 * k + q]).margin(1e-12));
    }
    CHECK(r[4].se.mixture.rho[k] == Approx(0.0).margin(1e-13));
  }
}

TEST_CASE("cg accumulator: sampling on the fly equals feeding the sampled frames", "[cg]") {
  // Online: the DEM offers every step (dt = 1e-3) and the accumulator picks one per interval.
  // Offline: only the frames at the sample times, as stored. Same samples, same numbers.
  const CgParams p = window_params();
  const Frame base = random_frame(22);
  auto frame_at = [&](double t) {
    Frame f = base;
    f.t = t;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (f.species[i] != sift::base) f.position[i] += t * f.velocity[i];
    return f;
  };
  CgAccumulator online(p);
  std::vector<double> taken;
  for (int step = 0; step <= 450; ++step) {
    const double t = 1e-3 * step;
    if (online.wants(t)) {
      online.add(frame_at(t));
      taken.push_back(t);
    }
  }
  CgAccumulator offline(p);
  for (double t : taken) offline.add(frame_at(t));
  CHECK(taken.size() == 41);  // 0 ... 0.40; after the last window ends nothing is wanted
  const auto& a = online.results();
  const auto& b = offline.results();
  REQUIRE(a.size() == b.size());
  for (std::size_t w = 0; w < a.size(); ++w) {
    CHECK(a[w].samples == b[w].samples);
    CHECK(a[w].mean.part[small].contact_stress == b[w].mean.part[small].contact_stress);
    CHECK(a[w].se.mixture.velocity == b[w].se.mixture.velocity);
  }
}

TEST_CASE("cg accumulator: windows that start between lattice times take lattice samples only",
          "[cg]") {
  // Windows [0.045, 0.145], ...: the samples are those at 0.05, 0.06, ... (as LAMMPS's dumps
  // every N steps would be), not one more at 0.045, where the windows begin.
  CgParams p = window_params();
  p.windows = {0.045, 0.245, 0.1};
  p.steady_t0 = 0.145;
  p.steady_t1 = 0.345;
  const Frame f = random_frame(25, 20, 2);
  CgAccumulator acc(p, make_grid(p, f));
  std::vector<double> taken;
  for (int step = 0; step <= 400; ++step) {
    const double t = 1e-3 * step;
    if (!acc.wants(t)) continue;
    Frame g = f;
    g.t = t;
    acc.add(g);
    taken.push_back(t);
  }
  REQUIRE(!taken.empty());
  CHECK(taken.front() == Approx(0.05));
  for (double t : taken) CHECK(std::abs(t / 0.01 - std::round(t / 0.01)) < 1e-9);
  const auto& r = acc.results();
  CHECK(r[0].samples == 10);  // 0.05 ... 0.14
  CHECK(r[1].samples == 10);  // 0.15 ... 0.24
}

TEST_CASE("cg accumulator: samples stay on the sample-interval lattice when dt does not divide it",
          "[cg]") {
  const CgParams p = window_params();
  const Frame f = random_frame(24, 20, 2);
  CgAccumulator acc(p, make_grid(p, f));
  std::vector<double> taken;
  for (int step = 0; step * 0.003 <= 0.45; ++step) {
    const double t = 0.003 * step;
    if (!acc.wants(t)) continue;
    Frame g = f;
    g.t = t;
    acc.add(g);
    taken.push_back(t);
  }
  REQUIRE(taken.size() == 40);  // 0.40 would be taken at 0.402, after the last window
  for (std::size_t n = 0; n < taken.size(); ++n) {
    CHECK(taken[n] - 0.01 * n > -1e-12);
    CHECK(taken[n] - 0.01 * n < 0.003);
  }
}

TEST_CASE("cg accumulator: block standard errors and the temporal part of the kinetic stress",
          "[cg]") {
  // One particle whose mass changes from block to block and whose velocity flips sign from sample
  // to sample: rho's standard error is the block spread / sqrt(blocks), and the kinetic stress of
  // the mean includes the fluctuation m u u phi although the mean velocity is zero.
  CgParams p = window_params();
  p.windows = {0.0, -1.0, 1.0};  // no transient windows
  p.steady_t0 = 0.0;
  p.steady_t1 = 0.39;
  p.blocks = 4;  // blocks of length 0.0975
  Frame f;
  f.area = 1.0;
  f.position = {{0, 0, 1.0}};
  f.velocity = {{0, 0, 0}};
  f.radius = {0.5};
  f.mass = {1.0};
  f.species = {small};
  const double factors[4] = {1.0, 1.2, 0.9, 1.3};
  CgAccumulator acc(p, ProfileGrid::covering(-1.0, 3.0, 0.1));
  for (int n = 0; n < 40; ++n) {  // t = 0.00 .. 0.39, ten samples per block
    f.t = 0.01 * n;
    f.mass[0] = factors[std::min(static_cast<int>(f.t / 0.0975), 3)];
    f.velocity[0] = Eigen::Vector3d(n % 2 ? 2.0 : -2.0, 0, 0);
    acc.add(f);
  }
  const auto& r = acc.results();
  REQUIRE(r.size() == 1);
  CHECK(r[0].samples == 40);
  CHECK(r[0].blocks_used == 4);
  const ProfileGrid g = *acc.grid();
  const long k = g.first_at_or_above(1.0 - 1e-12);  // the node at the particle
  const double l0 = 1.25 / (2 * 0.6);               // Lucy l(0), c = 1.2
  const double mean = (1.0 + 1.2 + 0.9 + 1.3) / 4;
  double ss = 0;
  for (double x : factors) ss += (x - mean) * (x - mean);
  CHECK(r[0].mean.mixture.rho[k] == Approx(mean * l0).epsilon(1e-12));
  CHECK(r[0].se.mixture.rho[k] == Approx(std::sqrt(ss / 12.0) * l0).epsilon(1e-12));
  CHECK(r[0].mean.mixture.velocity[3 * k] == Approx(0.0).margin(1e-12));
  CHECK(r[0].mean.mixture.kinetic_stress[9 * k] == Approx(mean * l0 * 4.0).epsilon(1e-12));
}

TEST_CASE("cg accumulator: windows without samples are reported with zero means and NaN errors",
          "[cg]") {
  CgParams p = window_params();
  p.steady_t0 = 10.0;
  p.steady_t1 = 20.0;
  const Frame f = random_frame(23);
  CgAccumulator acc(p);
  acc.add(f);  // t = 0 only
  const auto& r = acc.results();
  REQUIRE(r.size() == 5);
  CHECK(r[0].samples == 1);
  CHECK(std::isnan(r[0].se.mixture.rho[0]));  // one block: no error estimate
  CHECK(r[4].samples == 0);
  CHECK(r[4].mean.nz() == r[0].mean.nz());
  CHECK(std::isnan(r[4].se.mixture.rho[0]));
}

TEST_CASE("cg accumulator: a checkpoint restores the running sums exactly", "[cg]") {
  const CgParams p = window_params();
  const Frame base = random_frame(25, 40, 4);
  auto frame_at = [&](int n) {
    Frame f = base;
    f.t = 0.01 * n;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (f.species[i] != sift::base) f.position[i] += f.t * f.velocity[i];
    return f;
  };
  CgAccumulator whole(p);
  for (int n = 0; n <= 40; ++n) whole.add(frame_at(n));

  const std::string path = "cg_checkpoint_test.h5";
  {
    CgAccumulator first(p);
    for (int n = 0; n <= 17; ++n) first.add(frame_at(n));  // window 0 done, 1 open, steady open
    sift::h5::File file(path, sift::h5::File::Mode::create_truncate);
    first.save(file.root().require_group("cg_accumulator"));
  }
  CgAccumulator resumed(p);
  {
    sift::h5::File file(path, sift::h5::File::Mode::read_only);
    resumed.restore(file.root().open_group("cg_accumulator"));
  }
  CHECK_FALSE(resumed.wants(0.17));
  CHECK(resumed.wants(0.18));
  for (int n = 18; n <= 40; ++n) resumed.add(frame_at(n));
  const auto& a = whole.results();
  const auto& b = resumed.results();
  REQUIRE(a.size() == b.size());
  for (std::size_t w = 0; w < a.size(); ++w) {
    CHECK(a[w].samples == b[w].samples);
    CHECK(a[w].mean.mixture.rho == b[w].mean.mixture.rho);
    CHECK(a[w].mean.part[large].contact_stress == b[w].mean.part[large].contact_stress);
    CHECK(a[w].blocks.size() == b[w].blocks.size());
  }
  // A checkpoint of other windows is refused.
  CgParams other = p;
  other.windows.length = 0.2;
  CgAccumulator wrong(other);
  {
    sift::h5::File file(path, sift::h5::File::Mode::read_only);
    CHECK_THROWS_AS(wrong.restore(file.root().open_group("cg_accumulator")), sift::IoError);
  }
  std::remove(path.c_str());
}

TEST_CASE("cg accumulator: the values it holds per node and window are those sift check bounds",
          "[cg]") {
  // held_values_per_node_window is what `sift check` multiplies by nodes and windows to refuse a
  // coarse-graining that cannot fit in memory (limits.max_profile_values): here against the
  // sizes of what an accumulator really keeps, every window's mean, errors and block fields,
  // and the block sums of moments (until 2026-12-17 check counted one value per node and
  // window, 1 900 times too few).
  const CgParams p = window_params();
  const Frame f = random_frame(26, 20, 2);
  const ProfileGrid g = make_grid(p, f);
  CgAccumulator acc(p, g);
  for (int step = 0; step <= 450; ++step) {
    const double t = 1e-3 * step;
    if (!acc.wants(t)) continue;
    Frame s = f;
    s.t = t;
    acc.add(s);
  }
  auto doubles = [](const CgFields& c) {
    std::size_t n = c.z.size();
    for_each_field(c, [&](const std::string&, int, const std::vector<double>& v) { n += v.size(); });
    return n;
  };
  const std::size_t nz = static_cast<std::size_t>(g.nz);
  const std::size_t sums = static_cast<std::size_t>(p.blocks) * Moments(g, false).data.size();
  CHECK(Moments(g, false).data.size() == static_cast<std::size_t>(Moments::linear_channels) * nz);
  int full = 0;
  for (const auto& r : acc.results()) {
    if (r.samples == 0) continue;
    std::size_t held = doubles(r.mean) + doubles(r.se) + sums;
    for (const auto& b : r.blocks) held += doubles(b);
    CHECK(doubles(r.mean) == static_cast<std::size_t>(CgFields::values_per_node) * nz);
    CHECK(static_cast<double>(held) <= held_values_per_node_window(p.blocks) * nz);
    if (r.blocks_used == p.blocks) {
      ++full;
      CHECK(static_cast<double>(held) == held_values_per_node_window(p.blocks) * nz);
    }
  }
  CHECK(full > 0);
}
