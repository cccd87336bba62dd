// Coarse-graining checked against numbers worked out by hand: one contact between two particles,
// static columns of spheres in force balance (the lithostatic stress and the extended stress
// below the base), and two kernels of equal variance on a smooth field.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>

#include "sift/cg/contact_point.hpp"
#include "sift/cg/fields.hpp"
#include "sift/cg/kernels/kernel.hpp"

using namespace sift::cg;
using sift::small, sift::large, sift::base;

namespace {

int add_particle(Frame& f, const Eigen::Vector3d& r, int species) {
  f.position.push_back(r);
  f.velocity.push_back(Eigen::Vector3d::Zero());
  f.radius.push_back(species == large ? 0.75 : 0.5);
  f.mass.push_back(species == large ? 3.375 : 1.0);
  f.species.push_back(species);
  return static_cast<int>(f.size()) - 1;
}

void add_contact(Frame& f, int i, int j, const Eigen::Vector3d& force) {
  Contact c;
  c.i = i;
  c.j = j;
  c.force = force;
  c.point = j == Contact::floor_wall ? wall_contact_point(f.position[i], f.radius[i])
                                     : contact_point(f.position[i], f.radius[i], f.position[j],
                                                     f.radius[j]);
  f.contacts.push_back(c);
}

// The single node of a grid at height z (z a multiple of dz).
long node(const ProfileGrid& g, double z) { return g.first_at_or_above(z - 1e-12); }

}  // namespace

TEST_CASE("cg hand: one small-large contact, stresses and beta at z = 1.2", "[cg]") {
  // Small i at z = 1, large j at z = 2.2 straight above: |r_ij| = 1.2, delta = 0.05,
  // c_ij = r_i - (0.5 - 0.025)(0, 0, -1) = (0, 0, 1.475), b_ij = (0, 0, -0.475), b_ji = (0, 0, 0.725).
  // Force on i from j: f = (0.2, 0, -3) (pushed down and along x). A = 2, Lucy w = 1 (c = 2).
  // With L the Lucy antiderivative: L(z - c_z) = L(-0.275) = 0.333767269, L(z - z_i) = L(0.2)
  // = 0.6227425, L(z - z_j) = L(-1) = 0.0546875, and l(-0.275) = 0.566429398.
  Frame f;
  f.area = 2.0;
  const int i = add_particle(f, {0, 0, 1.0}, small);
  const int j = add_particle(f, {0, 0, 2.2}, large);
  add_contact(f, i, j, {0.2, 0.0, -3.0});
  CHECK(f.contacts[0].point.z() == Approx(1.475));

  CgParams p;
  p.width = 1.0;
  p.dz = 0.1;
  p.z_min = -2.0;
  p.z_max = 5.0;
  const ProfileGrid g = make_grid(p, f);
  const long k = node(g, 1.2);
  REQUIRE(g.z(k) == Approx(1.2));

  SECTION("branch split") {
    const CgFields c = coarse_grain(f, p, g);
    const auto& s = c.part[small];
    const auto& l = c.part[large];
    // sigma^s_zz = f_z b_z psi = f_z (L(z - c_z) - L(z - z_i)) / A = -3 (-0.288975231) / 2
    CHECK(s.contact_stress[9 * k + 8] == Approx(0.433462846).epsilon(1e-8));
    CHECK(s.contact_stress[9 * k + 2] == Approx(-0.028897523).epsilon(1e-8));  // xz
    CHECK(s.contact_stress[9 * k + 6] == Approx(0.0).margin(1e-15));           // zx: b_x = 0
    // sigma^l_zz = (-f_z) (L(z - c_z) - L(z - z_j)) / A = 3 (0.279079769) / 2
    CHECK(l.contact_stress[9 * k + 8] == Approx(0.418619654).epsilon(1e-8));
    // beta^s = f l(z - c_z) / A
    CHECK(s.beta[3 * k + 0] == Approx(0.056642940).epsilon(1e-8));
    CHECK(s.beta[3 * k + 2] == Approx(-0.849644096).epsilon(1e-8));
    CHECK(l.beta[3 * k + 2] == Approx(0.849644096).epsilon(1e-8));
    // compression positive
    CHECK(c.mixture.contact_stress[9 * k + 8] > 0.0);
  }
  SECTION("equal split") {
    p.split = StressSplit::equal;
    const CgFields c = coarse_grain(f, p, g);
    // each constituent: 1/2 f_z r_ij,z psi_{i->j} = 1/2 f_z (L(z - z_j) - L(z - z_i)) / A
    CHECK(c.part[small].contact_stress[9 * k + 8] == Approx(0.42604125).epsilon(1e-8));
    CHECK(c.part[large].contact_stress[9 * k + 8] == Approx(0.42604125).epsilon(1e-8));
    // beta^s = f (l(z - z_i) + l(z - z_j)) / (2 A): l(0.2) = 5/8 0.9^3 1.3 = 0.5923125,
    // l(-1) = 5/8 0.5^3 2.5 = 0.1953125, so beta^s_z = -3 * 0.5 * 0.787625 / 2 = -0.59071875
    CHECK(c.part[small].beta[3 * k + 2] == Approx(-0.59071875).epsilon(1e-8));
  }
}

TEST_CASE("cg hand: static columns carry their weight to the base (extended stress)", "[cg]") {
  // Two columns in static equilibrium under tilted gravity: small-large-small on the floor wall,
  // and small-large on a fixed base particle (that contact listed base first). Every contact
  // carries the weight above it, so every flowing particle has F_i = 0.
  Frame f;
  f.area = 6.0;
  const double theta = 25.0 * M_PI / 180.0;
  f.gravity = Eigen::Vector3d(std::sin(theta), 0.0, -std::cos(theta));
  const Eigen::Vector3d& g = f.gravity;
  const int a0 = add_particle(f, {1, 1, 0.49}, small);
  const int a1 = add_particle(f, {1, 1, 0.49 + 1.24}, large);
  const int a2 = add_particle(f, {1, 1, 0.49 + 1.24 + 1.24}, small);
  const int b0 = add_particle(f, {3, 1, 0.0}, base);
  const int b1 = add_particle(f, {3, 1, 0.99}, small);
  const int b2 = add_particle(f, {3, 1, 0.99 + 1.24}, large);
  const double m0 = f.mass[a0], m1 = f.mass[a1], m2 = f.mass[a2], n1 = f.mass[b1], n2 = f.mass[b2];
  add_contact(f, a0, Contact::floor_wall, -(m0 + m1 + m2) * g);
  add_contact(f, a1, a0, -(m1 + m2) * g);
  add_contact(f, a2, a1, -m2 * g);
  add_contact(f, b0, b1, (n1 + n2) * g);  // force on the base particle from b1
  add_contact(f, b2, b1, -n2 * g);
  const double weight = m0 + m1 + m2 + n1 + n2;

  for (KernelKind kind : {KernelKind::lucy, KernelKind::gauss, KernelKind::heaviside})
    for (StressSplit split : {StressSplit::branch, StressSplit::equal}) {
      CgParams p;
      p.kernel = kind;
      p.split = split;
      p.width = 0.5;
      p.dz = 0.05;
      const ProfileGrid grid = make_grid(p, f);
      const CgFields c = coarse_grain(f, p, grid);
      const CgGradients d = coarse_grain_gradients(f, p, grid);
      with_kernel(kind, p.width, [&](const auto& k) {
        for (long n = 0; n < grid.nz; ++n) {
          const double z = grid.z(n);
          // Lithostatic: sigma_{alpha z}(z) = -g_alpha int_z^inf rho dz', in closed form.
          double above = 0.0;
          for (std::size_t i = 0; i < f.size(); ++i)
            if (f.species[i] != base) above += f.mass[i] * (1.0 - k.antiderivative(z - f.position[i].z()));
          above /= f.area;
          for (int a = 0; a < 3; ++a)
            CHECK(c.mixture.contact_stress[9 * n + 3 * a + 2] ==
                  Approx(-g[a] * above).margin(1e-13 * weight));
          // Per constituent, F_i = 0: the balance has no particle term.
          for (int v = 0; v < 2; ++v)
            for (int a = 0; a < 3; ++a)
              CHECK(-d.contact_stress_dz[v][3 * n + a] + c.part[v].rho[n] * g[a] +
                        c.part[v].beta[3 * n + a] ==
                    Approx(0.0).margin(1e-12 * weight));
          CHECK(c.mixture.kinetic_stress[9 * n + 8] == 0.0);
        }
      });
      // Below every particle's support the stress is the whole weight per area; above, nothing.
      CHECK(grid.z(0) <= 0.49 - kernel_cutoff(kind, p.width));
      CHECK(c.mixture.contact_stress[8] == Approx(weight * std::cos(theta) / f.area).epsilon(1e-13));
      CHECK(c.mixture.contact_stress[2] == Approx(-weight * std::sin(theta) / f.area).epsilon(1e-13));
      CHECK(c.mixture.stress[9 * (grid.nz - 1) + 8] == Approx(0.0).margin(1e-13));
    }
}

TEST_CASE("cg hand: Lucy and Gauss of equal variance agree on a smooth field", "[cg]") {
  // A fine lattice of particles whose mass and velocity vary smoothly with z: the fields are the
  // kernel-smoothed profiles, which for two kernels of equal variance differ only by the fourth
  // moment term, (mu4_L - mu4_G) m''''/24 ~ 2e-4 here.
  Frame f;
  f.area = 1.0;
  const double h = 0.01, lambda = 10.0, kw = 2 * M_PI / lambda;
  for (int n = 0; n <= 2000; ++n) {
    const double z = n * h;
    add_particle(f, {0, 0, z}, small);
    f.mass.back() = h * (1.0 + 0.5 * std::sin(kw * z));
    f.velocity.back() = Eigen::Vector3d(1.0 + 0.1 * z + 0.2 * std::cos(kw * z), 0.0, 0.05 * z);
  }
  CgParams lucy;
  lucy.width = 1.0;  // c = 2: variance c^2 * 2/21
  lucy.dz = 0.25;
  CgParams gauss = lucy;
  gauss.kernel = KernelKind::gauss;
  // Truncated at 3 sigma the Gaussian's variance is w^2 (1 - 6 phi(3) / erf(3/sqrt 2)).
  const double trunc = 1.0 - 6.0 * std::exp(-4.5) / std::sqrt(2 * M_PI) / std::erf(3 / std::sqrt(2.0));
  gauss.width = std::sqrt(4.0 * 2.0 / 21.0 / trunc);
  const ProfileGrid g = make_grid(lucy, f);
  const CgFields a = coarse_grain(f, lucy, g);
  const CgFields b = coarse_grain(f, gauss, g);
  int checked = 0;
  for (long n = 0; n < g.nz; ++n) {
    const double z = g.z(n);
    if (z < 5.0 || z > 15.0) continue;
    ++checked;
    CHECK(a.mixture.rho[n] == Approx(b.mixture.rho[n]).epsilon(1e-3));
    CHECK(a.mixture.velocity[3 * n] == Approx(b.mixture.velocity[3 * n]).epsilon(1e-3));
    // and both are the underlying profile smoothed to second order, m + var m''/2
    const double var = 4.0 * 2.0 / 21.0;
    CHECK(a.mixture.rho[n] ==
          Approx(1.0 + 0.5 * std::sin(kw * z) * (1.0 - 0.5 * var * kw * kw)).margin(2e-3));
  }
  CHECK(checked > 30);
}
