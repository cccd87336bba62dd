#pragma once
// Particle data as structure-of-arrays, in the engine's internal order: flowing particles first
// (indices [0, n_flow)), re-sorted by cell at every neighbour-list rebuild so that neighbours sit
// close in memory, then the fixed base particles ([n_flow, size())), sorted once. id[k] is the
// particle's stable public index (flowing: small ones 0..n_small-1, then large ones; base after).
#include <cstddef>
#include <vector>

namespace sift::dem {

struct Particles {
  std::vector<double> x, y, z;     // position (x, y wrapped into the box at rebuilds)
  std::vector<double> vx, vy, vz;  // velocity
  std::vector<double> wx, wy, wz;  // angular velocity
  std::vector<double> fx, fy, fz;  // total force (contacts + gravity) at the current positions
  std::vector<double> tx, ty, tz;  // torque about the centre
  std::vector<double> radius, mass, inv_mass, inv_inertia;
  std::vector<int> species;
  std::vector<int> id;
  int n_flow = 0;

  std::size_t size() const { return x.size(); }
  int n_base() const { return static_cast<int>(size()) - n_flow; }

  void resize(std::size_t n) {
    for (auto* v : doubles()) v->assign(n, 0.0);
    species.assign(n, 0);
    id.assign(n, 0);
  }

  // Every per-particle double array, for permutation and copying.
  std::vector<std::vector<double>*> doubles() {
    return {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz,
            &radius, &mass, &inv_mass, &inv_inertia};
  }

  // Reorder the first perm.size() entries: new[k] = old[perm[k]].
  void permute_prefix(const std::vector<int>& perm) {
    std::vector<double> tmp(perm.size());
    for (auto* v : doubles()) {
      for (std::size_t k = 0; k < perm.size(); ++k) tmp[k] = (*v)[perm[k]];
      std::copy(tmp.begin(), tmp.end(), v->begin());
    }
    std::vector<int> itmp(perm.size());
    for (auto* v : {&species, &id}) {
      for (std::size_t k = 0; k < perm.size(); ++k) itmp[k] = (*v)[perm[k]];
      std::copy(itmp.begin(), itmp.end(), v->begin());
    }
  }
};

}  // namespace sift::dem
