#pragma once
// Writers of other codes' output formats, for the interop tests only: a Frame (scaled units,
// file units = scaled units with density 6/pi, so a diameter-1 particle has mass 1) written the
// way MercuryDPM, LAMMPS and LIGGGHTS write theirs (layouts in coupling/interop/*_reader.cpp and
// docs/interop.md), with %.17g so that numbers read back exactly. File species: MercuryDPM 0 small,
// 1 large, 2 base; LAMMPS/LIGGGHTS atom types 1 small, 2 large, 3 base; ids 1-based.
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "sift/cg/frame.hpp"

namespace sift::coupling::interop::testing {

inline Eigen::Vector3d nearest_image(const cg::Frame& f, Eigen::Vector3d d) {
  if (f.length_x > 0) d.x() -= f.length_x * std::round(d.x() / f.length_x);
  if (f.length_y > 0) d.y() -= f.length_y * std::round(d.y() / f.length_y);
  return d;
}

// Vectors and scalars as text that strtod reads back bit for bit.
inline std::string g17(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
inline std::string g17(const Eigen::Vector3d& v) {
  return g17(v.x()) + " " + g17(v.y()) + " " + g17(v.z());
}

// Unit normal n from j to i and the split f = fn n + ft t; walls: n = e_z (the floor is below).
struct NormalSplit {
  Eigen::Vector3d n, t;
  double fn, ft;
};
inline NormalSplit split_force(const cg::Frame& f, const cg::Contact& c) {
  NormalSplit s;
  s.n = c.j == cg::Contact::floor_wall
            ? Eigen::Vector3d(0, 0, 1)
            : nearest_image(f, f.position[c.i] - f.position[c.j]).normalized();
  s.fn = c.force.dot(s.n);
  const Eigen::Vector3d tv = c.force - s.fn * s.n;
  s.ft = tv.norm();
  s.t = s.ft > 0 ? Eigen::Vector3d(tv / s.ft) : Eigen::Vector3d::Zero();
  return s;
}

// MercuryDPM NAME.data + NAME.fstat, appending one frame. Particle pairs in both orientations,
// as MercuryDPM writes them; walls once with j = -1.
inline void append_mercurydpm(const std::string& stem, const cg::Frame& f) {
  std::ofstream data(stem + ".data", std::ios::app), fstat(stem + ".fstat", std::ios::app);
  data << f.size() << " " << g17(f.t) << " 0 0 -1 " << g17(f.length_x) << " " << g17(f.length_y)
       << " 20\n";
  for (std::size_t i = 0; i < f.size(); ++i)
    data << g17(f.position[i]) << " " << g17(f.velocity[i]) << " " << g17(f.radius[i])
         << " 0 0 0 0 0 0 " << f.species[i] << "\n";
  fstat << "# " << g17(f.t) << " 1\n# 0 0 -1 " << g17(f.length_x) << " " << g17(f.length_y)
        << " 20\n# 0.5 0.75 0 0 0 0\n";
  for (const cg::Contact& c : f.contacts) {
    const NormalSplit s = split_force(f, c);
    auto line = [&](int i, int j, double sign) {
      fstat << g17(f.t) << " " << i << " " << j << " " << g17(c.point) << " 0.01 0 " << g17(s.fn)
            << " " << g17(s.ft) << " " << g17(Eigen::Vector3d(sign * s.n)) << " "
            << g17(Eigen::Vector3d(sign * s.t)) << "\n";
    };
    line(c.i, c.j, 1.0);
    if (c.j != cg::Contact::floor_wall) line(c.j, c.i, -1.0);
  }
}

inline int lammps_type(int species) { return species + 1; }

// LAMMPS `dump custom ... id type x y z vx vy vz omegax omegay omegaz radius` frame (atoms in
// reverse order, so that ids, not lines, must identify them), with ITEM: TIME if with_time.
// With wall_columns, the floor wall's force on each atom as sift's LAMMPS deck dumps it
// (v_wall_fx v_wall_fy v_wall_fz; zero without a wall contact).
inline void append_lammps_atoms(const std::string& path, const cg::Frame& f, long step,
                                bool with_time, bool wall_columns = false) {
  std::ofstream o(path, std::ios::app);
  if (with_time) o << "ITEM: TIME\n" << g17(f.t) << "\n";
  o << "ITEM: TIMESTEP\n"
    << step << "\nITEM: NUMBER OF ATOMS\n"
    << f.size() << "\nITEM: BOX BOUNDS pp pp fm\n0 " << g17(f.length_x) << "\n0 " << g17(f.length_y)
    << "\n-1 20\nITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius"
    << (wall_columns ? " v_wall_fx v_wall_fy v_wall_fz" : "") << "\n";
  std::vector<Eigen::Vector3d> wall(f.size(), Eigen::Vector3d::Zero());
  for (const cg::Contact& c : f.contacts)
    if (c.j == cg::Contact::floor_wall) wall[c.i] = c.force;
  for (std::size_t k = f.size(); k-- > 0;) {
    o << k + 1 << " " << lammps_type(f.species[k]) << " " << g17(f.position[k]) << " "
      << g17(f.velocity[k]) << " 0 0 0 " << g17(f.radius[k]);
    if (wall_columns) o << " " << g17(wall[k]);
    o << "\n";
  }
}

// LAMMPS `dump local` of property/local patom1 patom2 + pair/local dist force fx fy fz p1 p2 p3
// p4 p10 p11 p12: each pair once (as LAMMPS's half neighbour list has it). Wall contacts go to
// the particle dump (append_lammps_atoms with wall_columns), not here.
inline void append_lammps_contacts(const std::string& path, const cg::Frame& f, long step) {
  std::size_t pairs = 0;
  for (const cg::Contact& c : f.contacts) pairs += c.j != cg::Contact::floor_wall;
  std::ofstream o(path, std::ios::app);
  o << "ITEM: TIMESTEP\n"
    << step << "\nITEM: NUMBER OF ENTRIES\n"
    << pairs << "\nITEM: BOX BOUNDS pp pp fm\n0 " << g17(f.length_x) << "\n0 "
    << g17(f.length_y)
    << "\n-1 20\nITEM: ENTRIES c_P[1] c_P[2] c_F[1] c_F[2] c_F[3] c_F[4] c_F[5] c_F[6] c_F[7] "
       "c_F[8] c_F[9] c_F[10] c_F[11] c_F[12]\n";
  for (const cg::Contact& c : f.contacts) {
    if (c.j == cg::Contact::floor_wall) continue;
    const Eigen::Vector3d d = nearest_image(f, f.position[c.i] - f.position[c.j]);
    const NormalSplit s = split_force(f, c);
    const Eigen::Vector3d fn = s.fn * s.n, ft = c.force - fn;
    o << c.i + 1 << " " << c.j + 1 << " " << g17(d.norm()) << " " << g17(s.fn) << " " << g17(fn)
      << " " << g17(ft) << " " << g17(ft.norm()) << " " << g17(d) << "\n";
  }
}

// LIGGGHTS `dump local` of pair/gran/local id pos force force_normal force_tangential
// contactPoint delta (22 columns); pairs listed in both orientations when both_ways.
inline void append_liggghts_contacts(const std::string& path, const cg::Frame& f, long step,
                                     bool both_ways) {
  std::ofstream o(path, std::ios::app);
  const std::size_t m = f.contacts.size() * (both_ways ? 2 : 1);
  o << "ITEM: TIMESTEP\n"
    << step << "\nITEM: NUMBER OF ENTRIES\n"
    << m << "\nITEM: BOX BOUNDS pp pp fm\n0 " << g17(f.length_x) << "\n0 " << g17(f.length_y)
    << "\n-1 20\nITEM: ENTRIES";
  for (int k = 1; k <= 22; ++k) o << " c_C[" << k << "]";
  o << "\n";
  for (const cg::Contact& c : f.contacts) {
    const NormalSplit s = split_force(f, c);
    auto line = [&](int i, int j, double sign) {
      const Eigen::Vector3d force = sign * c.force, fn = sign * s.fn * s.n;
      const double periodic =
          (f.position[i] - f.position[j]) != nearest_image(f, f.position[i] - f.position[j]);
      o << g17(f.position[i]) << " " << g17(f.position[j]) << " " << i + 1 << " " << j + 1 << " "
        << periodic << " " << g17(force) << " " << g17(fn) << " "
        << g17(Eigen::Vector3d(force - fn)) << " 0.01 " << g17(c.point) << "\n";
    };
    line(c.i, c.j, 1.0);
    if (both_ways) line(c.j, c.i, -1.0);
  }
}

}  // namespace sift::coupling::interop::testing
