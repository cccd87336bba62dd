#pragma once
// What one particle or one contact deposits on the profile grid (DESIGN §3), apart from how it is
// deposited (moments.cpp: binned or evaluated point terms, step sums, threads). In the spirit of
// MercuryCG's split of a CG into coordinates, kernel and fields: these functions are the fields.
//
// A particle i of constituent v, mass m_i, velocity u_i, at height z_i deposits, with weight
// phi(z - z_i) and per unit periodic area A:
//   rho^v += m_i,   p^v += m_i u_i,   M2^v += m_i u_i u_i.
//
// A contact deposits contact lines: a line of constituent v from a start point r_a to an end
// point r_b (branch b = r_a - r_b) carrying f, the force on the particle at the start, adds
//   sigma^{c,v}(z) += f (x) b psi(z)/A,   psi the kernel averaged along the line.
// With partners (DESIGN §3):
//   same or other species, branch split: i's line r_i -> c_ij with f, j's line r_j -> c_ij with
//     -f; between species the interaction force beta^s += f_s phi(z - c_z) (f_s: the force on the
//     small one), so the partial momentum balances close;
//   other species, equal split: each constituent carries half of the whole line r_i -> r_j, and
//     beta^s takes f_s/2 at each of the two centres;
//   a wall partner (base particle or the floor wall): the extended line r_i -> c_ij, then
//     straight down from c_ij to -infinity, so the boundary force enters the stress (psi^inf).
// A base particle never carries a field: a base-base or base-wall contact deposits nothing, and a
// base-flowing contact is the flowing particle's, with i and j swapped and the force negated.
#include <Eigen/Core>
#include <array>
#include <utility>

#include "sift/cg/cg_params.hpp"
#include "sift/cg/frame.hpp"

namespace sift::cg {

// rho, p (x, y, z) and M2 (xx yy zz xy xz yz) of one particle per unit area, in the channel
// order of Moments (rho(v), p(v, 0..2), m2(v, 0..5)).
inline std::array<double, 10> particle_deposit(double mass_per_area, const Eigen::Vector3d& u) {
  const double m = mass_per_area;
  return {m,
          m * u.x(), m * u.y(), m * u.z(),
          m * u.x() * u.x(), m * u.y() * u.y(), m * u.z() * u.z(),
          m * u.x() * u.y(), m * u.x() * u.z(), m * u.y() * u.z()};
}

// One contact line of constituent v. The start is always a particle centre; the end is a particle
// centre (end >= 0) or the contact point (end == at_contact_point).
struct ContactLine {
  static constexpr int at_contact_point = -1;
  int v = small;
  Eigen::Vector3d f = Eigen::Vector3d::Zero();  // force on the start particle, divided by A
  Eigen::Vector3d b = Eigen::Vector3d::Zero();  // branch: start - end (nearest image)
  int start = 0, end = at_contact_point;
  double z_start = 0.0, z_end = 0.0;
};

struct ContactDeposit {
  enum class Kind {
    none,                 // base-base or base-wall: no flowing particle
    wall,                 // line[0], extended straight down from its end (the contact point)
    same_species,         // line[0] (i) and line[1] (j), both ending at the contact point
    interspecies,         // the same, with beta_s at the contact point
    interspecies_equal,   // line[0] (v_i) and line[1] (v_j), both r_i -> r_j with f/2;
                          // beta_s split evenly between the two centres
  };
  Kind kind = Kind::none;
  ContactLine line[2];
  Eigen::Vector3d beta_s = Eigen::Vector3d::Zero();  // the force on the small particle, / A
  double z_contact = 0.0;                            // height of the contact point
};

// The deposit of contact ct of frame f (indices already checked), forces divided by the area.
// Inline: the sampler calls it once per contact in its hot loop.
inline ContactDeposit contact_deposit(const Contact& ct, const Frame& f, StressSplit split, double inv_area) {
  using Kind = ContactDeposit::Kind;
  ContactDeposit d;
  int i = ct.i, j = ct.j;
  Eigen::Vector3d force = ct.force * inv_area;
  bool j_wall = j == Contact::floor_wall || f.species[j] == base;
  if (f.species[i] == base) {
    if (j_wall) return d;  // Kind::none
    std::swap(i, j);
    force = -force;
    j_wall = true;
  }
  d.z_contact = ct.point.z();
  const int vi = f.species[i];
  const Eigen::Vector3d bi = f.nearest_image(f.position[i] - ct.point);
  ContactLine& li = d.line[0];
  li.v = vi;
  li.f = force;
  li.b = bi;
  li.start = i;
  li.z_start = f.position[i].z();
  li.z_end = d.z_contact;
  if (j_wall) {
    d.kind = Kind::wall;
    return d;
  }

  const int vj = f.species[j];
  const Eigen::Vector3d bj = f.nearest_image(f.position[j] - ct.point);
  const double sign_s = vi == small ? 1.0 : -1.0;  // beta^s gets +f when i is small
  ContactLine& lj = d.line[1];
  if (vi != vj && split == StressSplit::equal) {
    // Half of the whole line r_i -> r_j to each constituent.
    d.kind = Kind::interspecies_equal;
    const Eigen::Vector3d half = 0.5 * force;
    const Eigen::Vector3d rij = bi - bj;
    li.f = half;
    li.b = rij;
    li.end = j;
    li.z_end = f.position[j].z();
    lj = li;
    lj.v = vj;
    d.beta_s = sign_s * half;  // at each centre
    return d;
  }
  d.kind = vi == vj ? Kind::same_species : Kind::interspecies;
  lj.v = vj;
  lj.f = -force;
  lj.b = bj;
  lj.start = j;
  lj.z_start = f.position[j].z();
  lj.z_end = d.z_contact;
  if (vi != vj) d.beta_s = sign_s * force;
  return d;
}


}  // namespace sift::cg
