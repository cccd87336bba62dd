#pragma once
// The contact forces of the step, from LAMMPS's dumps.
//
// sift coarse-grains the forces that moved the particles: those of the step's force evaluation,
// with the half-step velocities v(t + dt/2) in the dashpots (velocity Verlet, in both engines).
// LAMMPS's `compute pair/local` evaluates each contact again when the dump is written, after the
// closing half kick: with v(t + dt) for the rank's own atoms and still v(t + dt/2) for ghosts
// (LAMMPS communicates ghost velocities before the force evaluation, not after the kick). Its
// dashpot forces differ by gamma times the change of the contact's relative velocity over that
// half kick. Summed over a collision the difference is gamma dt/2 times the rebound, a share
// ln(1/r_c) dt/t_c of the contact stress (1.0% at r_c = 0.6 and dt = t_c/50; measured 0.4-0.9%
// of sigma_zz and up to 2% of sigma_xz on a dense quick chute; docs/engines.md). The closing
// half kick is known from each atom's dumped total force and torque, so the step's force is
// restored:
//   normal:      F_n = k_n delta - gamma_n v_n(t + dt/2), from the two atoms alone;
//   tangential:  F_t = T + gamma_t dv_t,
// where dv_t is the half kick's change of the relative surface velocity (LAMMPS's full radii,
// dem::LeverArm::lammps) as pair/local saw it: i's always, j's unless j was a ghost, which the
// dumped normal force tells. T = -k_t xi - gamma_t v_t is the dumped tangential force before
// LAMMPS's Coulomb cut. The relation holds whether or not the step's force slid: a sliding
// contact's spring was reset so that the step's force is -k_t xi - gamma_t v_t(t + dt/2). Where
// the dumped force sits on its Coulomb bound, T is known only in direction; its length is then
// the one that puts the step's force on the step's bound mu |F_n|. Not restored: a contact that
// slides in the dump but not in the step (2 of 970 in the test), whose spring length the dump
// does not hold.
#include "sift/coupling/interop/raw_frame.hpp"
#include "sift/dem/dem_params.hpp"

namespace sift::coupling::lammps {

// Rewrites each particle-particle contact force of a frame of sift's deck (atom types 1 small,
// 2 large, 3 base, frozen; Format::lammps, whose contacts carry x_I - x_J and the tangential
// part) as the step's. Needs every atom's force and torque (the deck dumps fx fy fz tqx tqy tqz)
// and mass; the floor wall's forces (fix wall/gran's, of the step) are left as they are. Throws
// ConfigError naming the dump's line if the frame lacks them.
void restore_step_forces(interop::RawFrame& frame, const dem::DemParams& p);

}  // namespace sift::coupling::lammps
