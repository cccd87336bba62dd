#pragma once
// Velocity Verlet for translation and rotation of spheres (symplectic, second order):
//   v(t + dt/2) = v(t) + dt/2 F(t)/m,          w(t + dt/2) = w(t) + dt/2 T(t)/I,
//   x(t + dt)   = x(t) + dt v(t + dt/2),
//   F(t + dt), T(t + dt) from x(t + dt) and the half-step velocities (the dashpots see those),
//   v(t + dt)   = v(t + dt/2) + dt/2 F(t + dt)/m,  likewise w.
// Spheres need no orientation: contacts only see w through the surface velocity.
#include "sift/dem/particles.hpp"

namespace sift::dem {

// v += h F/m and w += h T/I for particles [begin, end).
void kick(Particles& p, int begin, int end, double h);

// The opening half of a step, fused: v += h F/m, w += h T/I, then x += dt v, for [begin, end);
// returns the largest squared deviation from the reference displacement since the last build,
// |x - (xr + tau ur, yr + tau vr, zr)|^2 (FlowReference), or +inf if some position is not finite.
// closing_kick_first: the previous step's closing kick (with the same F, T) is applied first in
// the same pass, bit for bit as kick() then kick_drift(): between steps inside one advance
// nothing reads the full-step velocities, so the engine saves a pass over the particles.
// packed: PackedPositions' records (x, y, z, a per particle), whose positions of [begin, end)
// the same pass refreshes (the radii never change).
// force_records: the forces and torques read from the pair loop's accumulator records
// (ForceAccumulator's layout, indexed by particle) instead of Particles' arrays, and each
// record then set to the start of the next sums, the body force m_i gravity (3 values) and no
// torque. The engine copies the records into the arrays only after its last step, and the
// force loop need not set its records again: two passes over every particle saved a step.
double kick_drift(Particles& p, const double* xr, const double* yr, const double* zr,
                  const double* ur, const double* vr, double tau, int begin, int end, double h,
                  double dt, double* packed, bool closing_kick_first = false,
                  double* force_records = nullptr, const double* gravity = nullptr);

}  // namespace sift::dem
