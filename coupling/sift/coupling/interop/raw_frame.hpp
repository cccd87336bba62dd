#pragma once
// One frame as another code wrote it, in that code's units and numbering, before sift's species
// map, fixed-particle rule and units are applied (to_frame). The readers (mercurydpm_reader,
// lammps_reader) only parse; every decision about what the numbers mean is made here, once.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "sift/cg/frame.hpp"
#include "sift/coupling/interop/interop_config.hpp"

namespace sift::coupling::interop {

// Where a record came from, for messages: "FILE:LINE".
struct Origin {
  std::string file;
  long line = 0;
};

struct RawParticle {
  long id = 0;       // the code's particle id (MercuryDPM: position in the .data frame)
  long species = 0;  // MercuryDPM species index / LAMMPS atom type
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double mass = -1.0;  // < 0: from the species' density and the radius
  // The total force and torque on the particle at the frame's step, where the dump has them
  // (LAMMPS: fx fy fz tqx tqy tqz); lammps::restore_step_forces needs them.
  bool has_force = false;
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  long line = 0;
};

struct RawContact {
  static constexpr long wall = -1;  // id_j for any wall (all walls are the chute's floor)
  long id_i = 0;
  long id_j = 0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // on i from j
  Eigen::Vector3d tangential = Eigen::Vector3d::Zero();  // its tangential part, where known
  // Contact point; when absent, branch = x_i - x_j (nearest image) and overlap give it.
  bool has_point = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d branch = Eigen::Vector3d::Zero();
  long line = 0;
};

struct RawFrame {
  double t = 0.0;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // box
  std::vector<RawParticle> particles;
  std::vector<RawContact> contacts;
  std::string particle_file, contact_file;  // for messages (lines are in the records)
  long particle_header_line = 0, contact_header_line = 0;
};

// The Frame the coarse-graining takes: scaled units, species small/large/base, each contact once
// (a pair listed in both orientations, as MercuryDPM writes them, is kept in the first one met),
// force on i from j, contact points computed where the file has none. gravity_dir is the unit
// vector of g in the files' frame. Throws ConfigError naming file:line for an unknown species, a
// contact with an unknown particle, or a non-positive radius.
cg::Frame to_frame(const RawFrame& raw, const InteropConfig& io, const Eigen::Vector3d& gravity_dir);

}  // namespace sift::coupling::interop
