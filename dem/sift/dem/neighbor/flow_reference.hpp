#pragma once
// When the Verlet list must be rebuilt, in a flow.
//
// The classic criterion (rebuild once some particle has moved skin/2 since the build) is set by
// the fastest particle, and in a chute the fastest particles move at 5-6 sqrt(g d_s): the
// paper's soft scene rebuilt every 5-11 steps. But a list only goes stale when particles move
// relative to each other, and in a shear flow neighbours move almost together. So displacements
// are measured against a reference flow: at each build, the mean velocity V(z) of the flowing
// particles (x and y components, piecewise linear in z through bin means). Let tau be the time
// since the build, e_i = |dr_i - V(z_i0) tau| particle i's deviation from the reference
// displacement (a base particle, which never moves, deviates by |V(z_j0)| tau), e the largest
// deviation and L the largest slope |dV/dz|. For a pair farther apart than r = a_i + a_j + skin
// at the build (so not listed; D0 > r its distance then, every periodic image alike), the
// separation can have shrunk by at most
//     e_i + e_j + |V(z_i0) - V(z_j0)| tau  <=  2 e + L tau D0,
// so it is now at least D0 (1 - L tau) - 2 e. With L tau < 1 that grows with D0, so its least
// value is at D0 = r: the pair is still apart while 2 e + L tau r < skin, and r <= 2 a_max + skin
// for every pair type. At rest (V = 0) this
// is the classic criterion. The same bound keeps floor-wall candidates complete (|dz_i| <= e,
// since V has no z component). Positions are wrapped only at builds; the loops' one-shift
// minimum image (dem::Box) needs every displacement below a quarter of the box side, which is
// the criterion's second half. Any V would be correct; the mean flow makes e and L small.
#include "sift/dem/box.hpp"

#include <vector>

namespace sift::dem {

struct Particles;

struct FlowReference {
  // Nodes of V(z), z ascending; V is constant beyond the first and last node, zero without nodes.
  std::vector<double> z, vx, vy;

  // What the criterion needs, as plain values: the threads of a step each take a copy before
  // deciding, so that the thread which rebuilds cannot change it under the others.
  struct Bound {
    long long step = 0;  // the engine step of the build
    // Derived by finish(): the largest |dV/dz| and |V_x|, |V_y|, and the largest |V| over the
    // base particles' heights (base particles deviate by that times tau).
    double slope = 0.0, max_vx = 0.0, max_vy = 0.0, base_speed = 0.0;

    // Whether the list built at `step` still holds every pair that can touch: e the largest
    // deviation of a flowing particle, tau the time since the build, cutoff = 2 a_max + skin.
    bool holds(double e, double tau, double skin, double cutoff, Box box) const {
      const double dev = e > base_speed * tau ? e : base_speed * tau;
      return 2.0 * dev + slope * tau * cutoff < skin && dev + max_vx * tau < 0.25 * box.length &&
             dev + max_vy * tau < 0.25 * box.width;
    }
  } bound;

  // The mean velocity of the flowing particles in bins of height `bin` from the lowest one; bins
  // with fewer than min_count particles are left out. A non-finite velocity gives V = 0 (the
  // engine's state check then names the particle).
  static FlowReference measure(const Particles& p, double bin, long long step);
  static constexpr int min_count = 4;
  static constexpr double max_bins = 4096;

  // V at height z.
  void at(double zq, double& ux, double& uy) const;
  // Computes the derived bounds; base particles are p's [n_flow, size).
  void finish(const Particles& p);
};

}  // namespace sift::dem
