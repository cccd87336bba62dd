#include "sift/cg/deposits.hpp"

#include <utility>

namespace sift::cg {

ContactDeposit contact_deposit(const Contact& ct, const Frame& f, StressSplit split, double inv_area) {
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
