#pragma once
// What the pair loop measures of one contact and what a contact law gives back (the evaluator
// pattern of HOOMD-blue's pair potentials): the loop knows the geometry and nothing of the law's
// parameters or formulas; the law knows its parameters and nothing of lists, boxes or threads.
//
// A law is a struct with
//   struct Params { ... };                        its parameters for one species pair
//   static Params pair_params(const ContactPair&, const DemParams&);  one species pair's parameters
//   static ContactForce evaluate(const Params&, const ContactGeometry&, TangentialSpring&, double dt);
//   static double elastic_energy(const Params&, double delta, const TangentialSpring&);
// evaluate runs inside an `omp simd` batch: inline, no throwing, logging or allocation.

namespace sift::dem {

// What a law may use to derive a species pair's parameters: the pair's reduced mass and effective
// radius (each species has one radius, so both are per pair). Against a fixed base particle or
// the floor wall, m_ij = m_i; against the wall, r_eff = a_i.
struct ContactPair {
  double m_ij;   // m_i m_j / (m_i + m_j)
  double r_eff;  // a_i a_j / (a_i + a_j)
};

// Geometry (DESIGN §2) of a contact between i and j (j may be the floor wall):
struct ContactGeometry {
  double delta;       // overlap a_i + a_j - |r_i - r_j| > 0
  double nx, ny, nz;  // unit normal from j to i
  double vx, vy, vz;  // velocity of i's surface relative to j's at the contact point c
};

// The history a contact carries from step to step: the tangential spring (a length). The
// neighbour list keeps one per listed pair and zeroes it when the pair separates; a law with more
// history (rolling, twisting springs) needs more slots there (dem/neighbor/spring_store.hpp).
struct TangentialSpring {
  double x = 0.0, y = 0.0, z = 0.0;
};

// The force on i: f = normal n + (tx, ty, tz); the force on j is -f. Kept apart so the torque
// -l n x f_t carries no round-off from the normal part.
struct ContactForce {
  double normal;      // along n
  double tx, ty, tz;  // tangential part
};

}  // namespace sift::dem
