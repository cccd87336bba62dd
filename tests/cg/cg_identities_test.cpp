// Identities of the coarse-grained fields that hold for any configuration (DESIGN §3): checked on
// dense random packings with arbitrary antisymmetric pair forces, for every kernel and both splits.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <omp.h>
#include <algorithm>
#include <cmath>
#include <iomanip>

#include "cg/cg_test_frames.hpp"
#include "sift/cg/contact_point.hpp"
#include "sift/cg/fields.hpp"
#include "sift/cg/kernels/kernel.hpp"
#include "sift/cg/kernels/line_integral.hpp"
#include "sift/cg/moments.hpp"
#include "sift/cg/sample_cost.hpp"

using namespace sift::cg;
using sift::small, sift::large, sift::base;
using sift::cg::testing::random_frame;
using sift::cg::testing::total_forces;

namespace {

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

CgParams params_for(KernelKind kind, StressSplit split, double dz = 0.05) {
  CgParams p;
  p.kernel = kind;
  p.width = 0.6;
  p.split = split;
  p.dz = dz;
  return p;
}

Eigen::Vector3d nearest(const Frame& f, Eigen::Vector3d d) {
  d.x() -= f.length_x * std::round(d.x() / f.length_x);
  d.y() -= f.length_y * std::round(d.y() / f.length_y);
  return d;
}

// Direct evaluation of DESIGN §3 at one height, contact by contact, with the library's kernel
// and line integrals but none of its bookkeeping (endpoint coefficients, steps, prefix sums).
template <class K>
Eigen::Matrix3d reference_contact_stress(const K& k, const Frame& f, StressSplit split, int v,
                                         double z) {
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  auto line = [&](const Eigen::Vector3d& force, const Eigen::Vector3d& b, double za, double zb) {
    s += force * b.transpose() * line_average(k, z - za, z - zb) / f.area;
  };
  for (const Contact& c : f.contacts) {
    const bool jw = c.j < 0 || f.species[c.j] == base;
    const bool iw = f.species[c.i] == base;
    if (iw && jw) continue;
    for (int side = 0; side < 2; ++side) {
      const int p = side == 0 ? c.i : c.j;
      if (p < 0 || f.species[p] == base) continue;
      const int q = side == 0 ? c.j : c.i;
      const Eigen::Vector3d force = side == 0 ? c.force : Eigen::Vector3d(-c.force);
      const Eigen::Vector3d b = nearest(f, f.position[p] - c.point);
      const bool partner_wall = q < 0 || f.species[q] == base;
      const int vp = f.species[p];
      if (partner_wall) {
        if (vp != v) continue;
        line(force, b, f.position[p].z(), c.point.z());
        s.col(2) += force * downward_integral(k, z - c.point.z()) / f.area;
        continue;
      }
      const int vq = f.species[q];
      if (split == StressSplit::equal && vp != vq) {
        // Half of the line r_p -> r_q to each constituent (each side adds a quarter of
        // f (x) r_pq psi, the two sides together half).
        const Eigen::Vector3d bq = nearest(f, f.position[q] - c.point);
        const Eigen::Vector3d r_pq = b - bq;
        s += 0.25 * force * r_pq.transpose() *
             line_average(k, z - f.position[p].z(), z - f.position[q].z()) / f.area;
        continue;
      }
      if (vp == v) line(force, b, f.position[p].z(), c.point.z());
    }
  }
  return s;
}

// Sum_{i in F^v} F_i phi_i(z), the left side of the momentum identity.
template <class K>
Eigen::Vector3d force_density(const K& k, const Frame& f, int v, double z) {
  const auto F = total_forces(f);
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f.species[i] == v) out += F[i] * k.value(z - f.position[i].z()) / f.area;
  return out;
}

const KernelKind all_kernels[] = {KernelKind::lucy, KernelKind::gauss, KernelKind::heaviside};
const StressSplit all_splits[] = {StressSplit::branch, StressSplit::equal};

}  // namespace

TEST_CASE("cg contact point: c_ij == c_ji on the centre line (DESIGN §2 formula)", "[cg]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 100; ++n) {
    const Eigen::Vector3d ri(u(rng), u(rng), u(rng)), rj(u(rng), u(rng), u(rng));
    const double ai = 0.5 + 0.5 * std::abs(u(rng)), aj = 0.5 + 0.5 * std::abs(u(rng));
    const Eigen::Vector3d cij = contact_point(ri, ai, rj, aj);
    const Eigen::Vector3d cji = contact_point(rj, aj, ri, ai);
    CHECK(cij.x() == cji.x());
    CHECK(cij.y() == cji.y());
    CHECK(cij.z() == cji.z());
    const Eigen::Vector3d rij = ri - rj;
    const double delta = ai + aj - rij.norm();
    const Eigen::Vector3d design = ri - (ai - 0.5 * delta) * rij.normalized();
    CHECK((cij - design).norm() < 1e-14);
    CHECK((cij - rj).cross(rij).norm() < 1e-14);          // on the centre line
    if (delta > 0 && rij.norm() > std::abs(ai - aj)) {  // between the centres when neither
                                                        // centre is inside the other sphere
      const double s = (cij - rj).dot(rij) / rij.squaredNorm();
      CHECK(s > 0.0);
      CHECK(s < 1.0);
    }
  }
}

TEST_CASE("cg identities: integral of rho^v is M^v / A", "[cg]") {
  const Frame f = random_frame(1);
  double mass[2] = {0, 0};
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f.species[i] != base) mass[f.species[i]] += f.mass[i];
  for (KernelKind kind : all_kernels) {
    const CgParams p = params_for(kind, StressSplit::branch, 0.001);
    const CgFields c = coarse_grain(f, p, make_grid(p, f));
    // Node sums are the trapezoidal rule (the profile vanishes at both ends): accurate to dz^2
    // for Lucy (C^2), to dz for the kernels with jumps.
    const double tol = kind == KernelKind::lucy ? 1e-9 : 2e-3;
    for (int v = 0; v < 2; ++v) {
      double integral = 0.0;
      for (double r : c.part[v].rho) integral += r * p.dz;
      CHECK(integral == Approx(mass[v] / f.area).epsilon(tol));
    }
  }
}

TEST_CASE("cg identities: partial fields sum to the mixture", "[cg]") {
  const Frame f = random_frame(2);
  for (KernelKind kind : all_kernels)
    for (StressSplit split : all_splits) {
      const CgParams p = params_for(kind, split);
      const CgFields c = coarse_grain(f, p, make_grid(p, f));
      const auto& s = c.part[small];
      const auto& l = c.part[large];
      const auto& m = c.mixture;
      const double rho_ref = max_abs(m.rho);
      const double sk_ref = max_abs(m.kinetic_stress);
      const double sc_ref = max_abs(m.contact_stress);
      REQUIRE(rho_ref > 0);
      for (std::size_t k = 0; k < c.nz(); ++k) {
        CHECK(s.rho[k] + l.rho[k] == Approx(m.rho[k]).margin(1e-14 * rho_ref));
        if (m.rho[k] > 1e-8 * rho_ref) CHECK(s.phi[k] + l.phi[k] == Approx(1.0).epsilon(1e-14));
        for (int a = 0; a < 3; ++a) {
          const double p_sum = s.rho[k] * s.velocity[3 * k + a] + l.rho[k] * l.velocity[3 * k + a];
          CHECK(p_sum == Approx(m.rho[k] * m.velocity[3 * k + a]).margin(1e-12 * rho_ref));
        }
        for (int q = 0; q < 9; ++q) {
          const std::size_t n = 9 * k + q;
          CHECK(s.contact_stress[n] + l.contact_stress[n] ==
                Approx(m.contact_stress[n]).margin(1e-13 * sc_ref));
          CHECK(s.kinetic_stress[n] + l.kinetic_stress[n] + c.diffusive_stress[n] ==
                Approx(m.kinetic_stress[n]).margin(1e-12 * sk_ref));
          CHECK(m.stress[n] == Approx(m.kinetic_stress[n] + m.contact_stress[n]).margin(1e-13 * sc_ref));
        }
      }
    }
}

TEST_CASE("cg identities: contact stress equals the contact-by-contact definition", "[cg]") {
  const Frame f = random_frame(3);
  for (KernelKind kind : all_kernels)
    for (StressSplit split : all_splits) {
      const CgParams p = params_for(kind, split, 0.1);
      const ProfileGrid g = make_grid(p, f);
      const CgFields c = coarse_grain(f, p, g);
      with_kernel(kind, p.width, [&](const auto& k) {
        for (int v = 0; v < 2; ++v) {
          std::vector<Eigen::Matrix3d> ref;
          double ref_scale = 0.0;
          for (long n = 0; n < g.nz; n += 3) {
            ref.push_back(reference_contact_stress(k, f, split, v, g.z(n)));
            ref_scale = std::max(ref_scale, ref.back().cwiseAbs().maxCoeff());
          }
          REQUIRE(ref_scale > 0);
          REQUIRE(std::isfinite(ref_scale));
          for (long n = 0; n < g.nz; n += 3)
            for (int q = 0; q < 9; ++q) {
              INFO("kernel " << int(kind) << " split " << int(split) << " v " << v << " z "
                             << g.z(n) << " component " << q << std::setprecision(17) << " got "
                             << c.part[v].contact_stress[9 * n + q] << " reference "
                             << ref[n / 3](q / 3, q % 3));
              // The alpha-z column has no division by b_z; the x and y columns carry b_x / b_z,
              // which amplifies round-off by up to 1e3 (moments.cpp, steep_threshold).
              const double tol = q % 3 == 2 ? 1e-13 : 1e-10;
              CHECK(c.part[v].contact_stress[9 * n + q] ==
                    Approx(ref[n / 3](q / 3, q % 3)).margin(tol * ref_scale));
            }
        }
      });
    }
}

// beta^v (DESIGN §3) summed contact by contact, with the library's kernel value and nothing of
// its depositing machinery: the force on the small particle of every small-large contact,
// spread with phi(z - c_z) / A for the branch split, and with the mean of the two centres'
// kernels for the equal split (each constituent then owns half of the whole line r_i -> r_j,
// and only that placement keeps its momentum balance exact). (The old check,
// beta^s + beta^l = 0, held by construction.)
TEST_CASE("cg identities: beta is the small-large contact force density, contact by contact",
          "[cg]") {
  const Frame f = random_frame(4);
  for (KernelKind kind : all_kernels)
    for (StressSplit split : all_splits) {
      const CgParams p = params_for(kind, split);
      const ProfileGrid g = make_grid(p, f);
      const CgFields c = coarse_grain(f, p, g);
      with_kernel(kind, p.width, [&](const auto& k) {
        std::vector<Eigen::Vector3d> ref(static_cast<std::size_t>(g.nz), Eigen::Vector3d::Zero());
        double scale = 0.0;
        int pairs = 0;
        for (const Contact& ct : f.contacts) {
          if (ct.j < 0) continue;  // the floor wall is set W
          const int si = f.species[ct.i], sj = f.species[ct.j];
          if (si == base || sj == base || si == sj) continue;
          ++pairs;
          const Eigen::Vector3d on_small = si == small ? ct.force : Eigen::Vector3d(-ct.force);
          for (long n = 0; n < g.nz; ++n) {
            const double z = g.z(n);
            const double phi =
                split == StressSplit::branch
                    ? k.value(z - ct.point.z())
                    : 0.5 * (k.value(z - f.position[ct.i].z()) + k.value(z - f.position[ct.j].z()));
            ref[n] += on_small * phi / f.area;
          }
        }
        REQUIRE(pairs > 0);
        for (const auto& r : ref) scale = std::max(scale, r.cwiseAbs().maxCoeff());
        REQUIRE(scale > 0);
        for (long n = 0; n < g.nz; ++n)
          for (int a = 0; a < 3; ++a) {
            CHECK(c.part[small].beta[3 * n + a] == Approx(ref[n][a]).margin(1e-12 * scale));
            CHECK(c.part[large].beta[3 * n + a] == Approx(-ref[n][a]).margin(1e-12 * scale));
          }
      });
    }
}

TEST_CASE("cg identities: momentum balance per constituent at every node", "[cg]") {
  // sum_{i in F^v} F_i phi_i = -d sigma^{c,v}_{alpha z}/dz + rho^v g + beta^v, with the
  // analytic derivative; holds for every kernel (it uses kernel values only).
  for (unsigned seed : {5u, 6u})
    for (KernelKind kind : all_kernels)
      for (StressSplit split : all_splits) {
        const Frame f = random_frame(seed);
        const CgParams p = params_for(kind, split);
        const ProfileGrid g = make_grid(p, f);
        const CgFields c = coarse_grain(f, p, g);
        const CgGradients d = coarse_grain_gradients(f, p, g);
        with_kernel(kind, p.width, [&](const auto& k) {
          for (int v = 0; v < 2; ++v) {
            std::vector<Eigen::Vector3d> lhs(g.nz);
            double scale = 0.0;
            for (long n = 0; n < g.nz; ++n) {
              lhs[n] = force_density(k, f, v, g.z(n));
              scale = std::max(scale, lhs[n].cwiseAbs().maxCoeff());
            }
            REQUIRE(scale > 0);
            double worst = 0.0;
            for (long n = 0; n < g.nz; ++n)
              for (int a = 0; a < 3; ++a) {
                const double rhs = -d.contact_stress_dz[v][3 * n + a] +
                                   c.part[v].rho[n] * f.gravity[a] + c.part[v].beta[3 * n + a];
                worst = std::max(worst, std::abs(rhs - lhs[n][a]) / scale);
              }
            INFO("kernel " << int(kind) << " split " << int(split) << " v " << v);
            CHECK(worst < 1e-10);
          }
        });
      }
}

TEST_CASE("cg identities: analytic d sigma^c/dz is the derivative of the stress profile", "[cg]") {
  const Frame f = random_frame(7);
  for (StressSplit split : all_splits) {
    const CgParams p = params_for(KernelKind::lucy, split, 2e-3);
    const ProfileGrid g = make_grid(p, f);
    const CgFields c = coarse_grain(f, p, g);
    const CgGradients d = coarse_grain_gradients(f, p, g);
    for (int v = 0; v < 2; ++v) {
      const double scale = max_abs(d.contact_stress_dz[v]);
      double worst = 0.0;
      for (long n = 1; n + 1 < g.nz; ++n)
        for (int a = 0; a < 3; ++a) {
          const double fd = (c.part[v].contact_stress[9 * (n + 1) + 3 * a + 2] -
                             c.part[v].contact_stress[9 * (n - 1) + 3 * a + 2]) /
                            (2 * p.dz);
          worst = std::max(worst, std::abs(fd - d.contact_stress_dz[v][3 * n + a]) / scale);
        }
      CHECK(worst < 1e-4);
    }
  }
}

TEST_CASE("cg identities: mass balance d rho^v/dt = -d p^v_z/dz", "[cg]") {
  Frame f = random_frame(8);
  const CgParams p = params_for(KernelKind::lucy, StressSplit::branch, 0.05);
  const ProfileGrid g = make_grid(p, f);
  const CgGradients d = coarse_grain_gradients(f, p, g);
  auto moved = [&](double h) {
    Frame m = f;
    for (std::size_t i = 0; i < m.size(); ++i) m.position[i] += h * m.velocity[i];
    return coarse_grain(m, p, g);
  };
  double previous = 0.0;
  for (double h : {1e-2, 5e-3}) {
    const CgFields plus = moved(h), minus = moved(-h);
    for (int v = 0; v < 2; ++v) {
      const double scale = max_abs(d.momentum_dz[v]);
      double worst = 0.0;
      for (long n = 0; n < g.nz; ++n) {
        const double drho_dt = (plus.part[v].rho[n] - minus.part[v].rho[n]) / (2 * h);
        worst = std::max(worst, std::abs(drho_dt + d.momentum_dz[v][3 * n + 2]) / scale);
      }
      CHECK(worst < 1e-2 * (h / 1e-2) * (h / 1e-2));
      if (v == 0 && previous > 0) CHECK(worst < 0.35 * previous);  // second order in h
      if (v == 0) previous = worst;
    }
  }
}

TEST_CASE("cg fields: values at a node do not depend on the grid spacing", "[cg]") {
  const Frame f = random_frame(9);
  for (StressSplit split : all_splits) {
    CgParams coarse = params_for(KernelKind::lucy, split, 0.25);
    CgParams fine = params_for(KernelKind::lucy, split, 0.125);
    const CgFields a = coarse_grain(f, coarse, make_grid(coarse, f));
    const CgFields b = coarse_grain(f, fine, make_grid(fine, f));
    std::vector<std::pair<std::string, const std::vector<double>*>> fa, fb;
    for_each_field(a, [&](const std::string& n, int, const std::vector<double>& d) { fa.push_back({n, &d}); });
    for_each_field(b, [&](const std::string& n, int, const std::vector<double>& d) { fb.push_back({n, &d}); });
    REQUIRE(fa.size() == fb.size());
    for (std::size_t q = 0; q < fa.size(); ++q) {
      const int comps = static_cast<int>(fa[q].second->size() / a.nz());
      const double scale = std::max(max_abs(*fa[q].second), 1e-300);
      for (std::size_t k = 0; k < a.nz(); ++k) {
        // the same height on the fine grid, found by value (both are multiples of 0.125)
        const auto it = std::find(b.z.begin(), b.z.end(), a.z[k]);
        if (it == b.z.end()) continue;
        const std::size_t kb = static_cast<std::size_t>(it - b.z.begin());
        for (int cc = 0; cc < comps; ++cc) {
          INFO(fa[q].first << " z=" << a.z[k]);
          CHECK((*fa[q].second)[comps * k + cc] ==
                Approx((*fb[q].second)[comps * kb + cc]).margin(1e-13 * scale));
        }
      }
    }
  }
}

TEST_CASE("cg fields: results agree across thread counts", "[cg]") {
  const Frame f = random_frame(10, 300, 20);
  for (StressSplit split : all_splits) {
    CgParams one = params_for(KernelKind::lucy, split, 0.1);
    CgParams two = one;
    two.threads = 2;
    const ProfileGrid g = make_grid(one, f);
    const CgFields a = coarse_grain(f, one, g);
    const CgFields b = coarse_grain(f, two, g);
    std::vector<const std::vector<double>*> fa, fb;
    for_each_field(a, [&](const std::string&, int, const std::vector<double>& d) { fa.push_back(&d); });
    for_each_field(b, [&](const std::string&, int, const std::vector<double>& d) { fb.push_back(&d); });
    for (std::size_t q = 0; q < fa.size(); ++q) {
      const double scale = std::max(max_abs(*fa[q]), 1e-300);
      for (std::size_t n = 0; n < fa[q]->size(); ++n)
        CHECK((*fa[q])[n] == Approx((*fb[q])[n]).margin(1e-12 * scale));
    }
    const CgGradients da = coarse_grain_gradients(f, one, g);
    const CgGradients db = coarse_grain_gradients(f, two, g);
    for (int v = 0; v < 2; ++v)
      for (std::size_t n = 0; n < da.contact_stress_dz[v].size(); ++n)
        CHECK(da.contact_stress_dz[v][n] ==
              Approx(db.contact_stress_dz[v][n]).margin(1e-12 * max_abs(da.contact_stress_dz[v])));
  }
}

// A team smaller than cg.threads asks for (OMP_THREAD_LIMIT, or a region inside another, as
// here: nested regions get one thread) must still sample every contact and particle: with one
// chunk per asked thread, the chunks of the missing threads were dropped without a word.
TEST_CASE("cg fields: a smaller thread team than asked samples everything", "[cg]") {
  const Frame f = random_frame(10, 300, 20);
  CgParams one = params_for(KernelKind::lucy, StressSplit::branch, 0.1);
  CgParams two = one;
  two.threads = 2;
  const ProfileGrid g = make_grid(one, f);
  const CgFields a = coarse_grain(f, one, g);
  CgFields b;
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(1);  // the inner region gets a team of one
  int inner_team = 0;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    {
#pragma omp parallel num_threads(2)
      {
#pragma omp single
        inner_team = omp_get_num_threads();
      }
      b = coarse_grain(f, two, g);
    }
  }
  omp_set_max_active_levels(levels);
  REQUIRE(inner_team == 1);
  std::vector<const std::vector<double>*> fa, fb;
  for_each_field(a, [&](const std::string&, int, const std::vector<double>& d) { fa.push_back(&d); });
  for_each_field(b, [&](const std::string&, int, const std::vector<double>& d) { fb.push_back(&d); });
  REQUIRE(fa.size() == fb.size());
  for (std::size_t q = 0; q < fa.size(); ++q) {
    REQUIRE(fa[q]->size() == fb[q]->size());
    const double scale = std::max(max_abs(*fa[q]), 1e-300);
    for (std::size_t n = 0; n < fa[q]->size(); ++n)
      CHECK((*fa[q])[n] == Approx((*fb[q])[n]).margin(1e-12 * scale));
  }
}

// The binned route (cell power sums, binned_points.hpp) and the direct one (each point over its
// support) are two evaluations of the same sums; sample_moments picks either by cost, so both must
// give every channel, gradients included, to round-off: on a frame with interspecies, same-species
// and base contacts, both splits, one and two threads.
TEST_CASE("cg moments: binned and direct point terms agree", "[cg]") {
  const Frame f = random_frame(12, 300, 20);
  for (StressSplit split : all_splits)
    for (int threads : {1, 2}) {
      CgParams p = params_for(KernelKind::lucy, split, 0.1);
      p.threads = threads;
      REQUIRE(binnable(p.kernel, p.width, p.dz));
      const ProfileGrid g = make_grid(p, f);
      MomentWorkspace binned_work, direct_work;
      binned_work.route = MomentWorkspace::Route::binned;
      direct_work.route = MomentWorkspace::Route::direct;
      Moments binned, direct;
      sample_moments(f, p, g, binned, binned_work, true);
      sample_moments(f, p, g, direct, direct_work, true);
      for (int ch = 0; ch < Moments::all_channels; ++ch) {
        double scale = 1e-300;
        for (long k = 0; k < g.nz; ++k) scale = std::max(scale, std::abs(direct.at(ch, k)));
        for (long k = 0; k < g.nz; ++k) {
          INFO("channel " << ch << " node " << k << " threads " << threads);
          CHECK(binned.at(ch, k) == Approx(direct.at(ch, k)).margin(1e-12 * scale));
        }
      }
    }
}

