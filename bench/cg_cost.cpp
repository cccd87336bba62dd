// Cost of one coarse-graining sample on a synthetic frame of the paper's size (DESIGN §2: 5000
// small and 1481 large flowing particles over 83.3 x 5, plus a base), with about 25k contacts.
// The end-to-end budget (issue 5, <= 5% of DEM wall time at one sample per 0.01 s) is measured by
// bench/cg_overhead; this is the CG alone, per kernel and setting.
#include <fmt/core.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <random>
#include <string>
#include <cstdlib>
#include <vector>

#include "bench_cli.hpp"
#include "performance_doc.hpp"
#include "sift/cg/accumulator.hpp"
#include "sift/cg/contact_point.hpp"
#include "sift/cg/moments.hpp"
#include "sift/cg/sample_cost.hpp"

namespace cg = sift::cg;
using namespace sift::cg;
using sift::small, sift::large, sift::base;

namespace {

// Jittered lattice (spacing 1) of flowing particles above a base layer; contacts between lattice
// neighbours closer than the sum of radii plus 10% (about 25k, as in the paper scene).
cg::Frame paper_frame() {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> jitter(-0.08, 0.08), u01(0, 1);
  cg::Frame f;
  f.length_x = 83.3;
  f.length_y = 5.0;
  f.area = f.length_x * f.length_y;
  const double theta = 25.0 * M_PI / 180.0;
  f.gravity = {std::sin(theta), 0, -std::cos(theta)};
  const int nx = 83, ny = 5;
  const int n_small = 5000, n_large = 1481, n_flow = n_small + n_large;
  std::vector<int> species(n_flow, small);
  std::fill(species.begin() + n_small, species.end(), large);
  std::shuffle(species.begin(), species.end(), rng);
  const int layers = (n_flow + nx * ny - 1) / (nx * ny) + 1;
  std::vector<int> site(nx * ny * layers, -1);
  auto add = [&](double x, double y, double z, int s) {
    f.position.push_back({x, y, z});
    f.velocity.push_back(s == base ? Eigen::Vector3d::Zero() : Eigen::Vector3d(3.0 * z / 16, 0.1 * jitter(rng), 0.1 * jitter(rng)));
    f.radius.push_back(s == large ? 0.75 : 0.5);
    f.mass.push_back(s == large ? 3.375 : 1.0);
    f.species.push_back(s);
    return static_cast<int>(f.size()) - 1;
  };
  int placed = 0;
  for (int kz = 0; kz < layers; ++kz)
    for (int ky = 0; ky < ny; ++ky)
      for (int kx = 0; kx < nx; ++kx) {
        int s = base;
        if (kz > 0) {
          if (placed == n_flow) continue;
          s = species[placed++];
        }
        const double z = kz == 0 ? 0.0 : 0.1 + 1.0 * kz;
        site[(kz * ny + ky) * nx + kx] =
            add(kx + 0.5 + jitter(rng), ky + 0.5 + jitter(rng), z + jitter(rng), s);
      }
  auto at = [&](int kx, int ky, int kz) {
    if (kz < 0 || kz >= layers) return -1;
    return site[(kz * ny + (ky + ny) % ny) * nx + (kx + nx) % nx];
  };
  for (int kz = 0; kz < layers; ++kz)
    for (int ky = 0; ky < ny; ++ky)
      for (int kx = 0; kx < nx; ++kx) {
        const int i = at(kx, ky, kz);
        if (i < 0) continue;
        for (int dz = 0; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              if (dz == 0 && (dy < 0 || (dy == 0 && dx <= 0))) continue;  // each pair once
              const int j = at(kx + dx, ky + dy, kz + dz);
              if (j < 0 || (f.species[i] == base && f.species[j] == base)) continue;
              Eigen::Vector3d d = f.position[i] - f.position[j];
              d.x() -= f.length_x * std::round(d.x() / f.length_x);
              d.y() -= f.length_y * std::round(d.y() / f.length_y);
              if (d.norm() > 1.1 * (f.radius[i] + f.radius[j])) continue;
              cg::Contact c;
              c.i = j;  // upper particle first
              c.j = i;
              c.point = contact_point(f.position[j], f.radius[j], f.position[j] + d, f.radius[i]);
              c.force = Eigen::Vector3d(0.3 * jitter(rng), 0.3 * jitter(rng), -1.0 - u01(rng));
              f.contacts.push_back(c);
            }
      }
  return f;
}

double thread_cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

struct Timing {
  double wall_ms, cpu_ms;  // medians
};

// Medians of wall and thread CPU time: the machines here are shared, and CPU time is the
// steadier of the two when other jobs compete for the cores.
template <class F>
Timing median_ms(F&& work, int repeats) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_ms();
    work();
    cpu.push_back(thread_cpu_ms() - c0);
    wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

}  // namespace

// `cg_cost --profile N`: N samples of the default setting (Lucy w = 1, dz = 0.1, 1 thread) and
// nothing else, for instruction counts under callgrind
// (valgrind --tool=callgrind --toggle-collect='*sample_moments*' cg_cost --profile 3).
int profile(const cg::Frame& f, int n) {
  cg::CgParams p;
  const ProfileGrid g = make_grid(p, f);
  Moments m;
  MomentWorkspace work;
  for (int k = 0; k < n; ++k) sample_moments(f, p, g, m, work);
  fmt::print("cg_cost profile samples={} rho[nz/2]={:.17g}\n", n, m.at(Moments::rho(0), g.nz / 2));
  return 0;
}

// Binned against point by point (sample_cost.hpp), Lucy w = 1 on ever finer grids, 1 thread:
// each route forced, and the one sample_moments picks from the frame's counts.
void routes(const cg::Frame& f) {
  std::string table =
      "Point terms binned by cell or summed point by point (`bench/cg_cost.cpp`), the same frame, "
      "Lucy w = 1, 1 thread: median of 11 samples each; 1-minute load average at the start " +
      sift::bench::load_average() + ".\n\n"
      "| dz | nz | binned ms / sample | point by point ms / sample | picked | modelled ms (picked) |\n"
      "|---|---|---|---|---|---|\n";
  for (double dz : {0.1, 0.05, 0.025, 0.0125, 0.005}) {
    cg::CgParams p;
    p.dz = dz;
    const ProfileGrid g = make_grid(p, f);
    double ms[2];
    for (int r = 0; r < 2; ++r) {
      Moments m;
      MomentWorkspace work;
      work.route = r == 0 ? MomentWorkspace::Route::binned : MomentWorkspace::Route::direct;
      sample_moments(f, p, g, m, work);  // warm-up
      ms[r] = median_ms([&] { sample_moments(f, p, g, m, work); }, 11).wall_ms;
    }
    const cg::SampleCost c = cg::sample_cost(p, static_cast<double>(f.size() + f.contacts.size()),
                                             static_cast<double>(g.nz), g.dz, 1);
    fmt::print("cg_cost routes dz={} nz={} binned_ms={:.2f} direct_ms={:.2f} picked={} model_ms={:.2f}\n",
               dz, g.nz, ms[0], ms[1], c.binned ? "binned" : "direct", 1e3 * c.seconds);
    table += fmt::format("| {} | {} | {:.2f} | {:.2f} | {} | {:.2f} |\n", dz, g.nz, ms[0], ms[1],
                         c.binned ? "binned" : "point by point", 1e3 * c.seconds);
  }
  sift::bench::update_performance_section("cg_routes", table);
}

int main(int argc, char** argv) {
  sift::bench::take_write_docs_flag(argc, argv);
  const cg::Frame f = paper_frame();
  if (argc == 3 && std::string(argv[1]) == "--profile") return profile(f, std::atoi(argv[2]));
  long n_flow = 0;
  for (int s : f.species) n_flow += s != base;
  std::string table =
      "Coarse-graining cost per sample (`bench/cg_cost.cpp`), synthetic paper-size frame: "
      "median of 21 samples; shared 2-core machine, 1-minute load average at the start " +
      sift::bench::load_average() + ".\n\n"
      "| kernel | width | dz | threads | nz | particles | contacts | wall ms / sample | "
      "main-thread CPU ms / sample | accumulator wall ms / sample |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  double reference = 0.0;
  struct Case {
    cg::KernelKind kind;
    const char* name;
    double width, dz;
    int threads;
  };
  for (const Case& c : {Case{cg::KernelKind::lucy, "lucy", 1.0, 0.1, 1}, Case{cg::KernelKind::lucy, "lucy", 1.0, 0.1, 2},
                        Case{cg::KernelKind::lucy, "lucy", 1.0, 0.05, 1}, Case{cg::KernelKind::lucy, "lucy", 0.5, 0.1, 1},
                        Case{cg::KernelKind::gauss, "gauss", 1.0 / 1.6, 0.1, 1},
                        Case{cg::KernelKind::heaviside, "heaviside", 1.0, 0.1, 1}}) {
    cg::CgParams p;
    p.threads = c.threads;
    p.kernel = c.kind;
    p.width = c.width;
    p.dz = c.dz;
    p.windows = {0.0, 100.0, 1.0};  // every sample lands in one (or two) transient windows
    p.steady_t0 = p.steady_t1 = 0.0;
    const ProfileGrid g = make_grid(p, f);
    Moments m;
    MomentWorkspace work;
    sample_moments(f, p, g, m, work);  // warm-up
    const Timing ms = median_ms([&] { sample_moments(f, p, g, m, work); }, 21);
    CgAccumulator acc(p, g);
    cg::Frame fr = f;
    double t = 0.0;
    const Timing acc_ms = median_ms([&] { fr.t = (t += 0.01); acc.add(fr); }, 21);
    fmt::print("cg_cost scene=paper kernel={} width={} dz={} threads={} nz={} particles={} contacts={} "
               "median_ms={:.3f} cpu_median_ms={:.3f} accumulator_median_ms={:.3f} "
               "accumulator_cpu_median_ms={:.3f} ratio_to_first={:.2f}\n",
               c.name, c.width, c.dz, c.threads, g.nz, n_flow, f.contacts.size(), ms.wall_ms, ms.cpu_ms,
               acc_ms.wall_ms, acc_ms.cpu_ms, reference > 0 ? ms.wall_ms / reference : 1.0);
    if (reference == 0) reference = ms.wall_ms;
    table += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {:.2f} | {:.2f} | {:.2f} |\n", c.name, c.width,
                         c.dz, c.threads, g.nz, n_flow, f.contacts.size(), ms.wall_ms, ms.cpu_ms,
                         acc_ms.wall_ms);
  }
  sift::bench::update_performance_section("cg_cost", table);
  routes(f);
}
