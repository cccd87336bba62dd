#include "sift/coupling/lammps/lammps_deck.hpp"

#include <fmt/core.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sift/dem/contact/linear_spring_dashpot.hpp"
#include "sift/species.hpp"

namespace sift::coupling::lammps {

namespace {

// Density 6/pi makes the small particle's mass 1 (sift's mass unit) and a large one r^3.
constexpr double density = 6.0 / std::numbers::pi;

double species_mass(int s, double size_ratio) {
  return s == large ? size_ratio * size_ratio * size_ratio : 1.0;
}
double species_diameter(int s, double size_ratio) { return s == large ? size_ratio : 1.0; }

PairCoeffs coeffs(int ti, int tj, double m_ij, const dem::DemParams& p) {
  // LAMMPS's hooke + linear_history is sift's linear law (docs/engines.md).
  const auto pp = dem::LinearSpringDashpot::from_collision(
      m_ij, p.contact_time, p.restitution, p.friction, p.tangential_stiffness_ratio,
      p.tangential_damping_ratio);
  // mass_velocity damping: LAMMPS's damping force is eta_n m_ij v_n, so eta_n = gamma_n / m_ij;
  // its tangential damping is x_t times the normal one, as sift's gamma_t = (gamma_t/gamma_n) gamma_n.
  return PairCoeffs{ti, tj, pp.kn, pp.gn / m_ij, pp.kt, p.tangential_damping_ratio, pp.mu};
}

std::string law(const PairCoeffs& c) {
  return fmt::format("hooke {:.17g} {:.17g} tangential linear_history {:.17g} {:.17g} {:.17g} "
                     "damping mass_velocity",
                     c.kn, c.eta_n, c.kt, c.x_t, c.mu);
}

}  // namespace

std::vector<PairCoeffs> pair_coeffs(const dem::DemParams& p) {
  std::vector<PairCoeffs> out;
  const double m[2] = {species_mass(small, p.size_ratio), species_mass(large, p.size_ratio)};
  for (int a = 0; a < 2; ++a) {
    for (int b = a; b < 2; ++b) out.push_back(coeffs(a + 1, b + 1, m[a] * m[b] / (m[a] + m[b]), p));
    out.push_back(coeffs(a + 1, base + 1, m[a], p));  // a frozen partner: m_ij = m_a
    out.push_back(coeffs(a + 1, 0, m[a], p));              // the floor wall
  }
  return out;
}

void write_data_file(std::ostream& out, const dem::Scene& scene, const dem::DemParams& p) {
  const std::size_t n = scene.position.size();
  double z_top = 0.0;
  for (const auto& r : scene.position) z_top = std::max(z_top, r.z());
  fmt::print(out, "sift chute scene: {} particles, size ratio {:.17g} (LAMMPS units lj = sift's scaled units)\n\n",
             n, p.size_ratio);
  fmt::print(out, "{} atoms\n{} atom types\n\n", n, n_types);
  fmt::print(out, "0 {:.17g} xlo xhi\n0 {:.17g} ylo yhi\n{:.17g} {:.17g} zlo zhi\n\n", scene.length,
             scene.width, -p.size_ratio, z_top + 4.0 * p.size_ratio);
  fmt::print(out, "Atoms # sphere\n\n");
  for (std::size_t k = 0; k < n; ++k) {
    const auto& r = scene.position[k];
    const int s = scene.species[k];
    const double x = r.x() - scene.length * std::floor(r.x() / scene.length);
    const double y = r.y() - scene.width * std::floor(r.y() / scene.width);
    fmt::print(out, "{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", k + 1, s + 1,
               species_diameter(s, p.size_ratio), density, x, y, r.z());
  }
  fmt::print(out, "\nVelocities\n\n");
  for (std::size_t k = 0; k < n; ++k) {
    const bool fixed = scene.species[k] == base;
    const auto& v = scene.velocity[k];
    const auto& w = scene.omega[k];
    fmt::print(out, "{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", k + 1,
               fixed ? 0.0 : v.x(), fixed ? 0.0 : v.y(), fixed ? 0.0 : v.z(), fixed ? 0.0 : w.x(),
               fixed ? 0.0 : w.y(), fixed ? 0.0 : w.z());
  }
}

std::string input_deck(const dem::DemParams& p, const dem::Scene& scene, const Segment& s) {
  std::string d;
  auto line = [&](const std::string& l) { d += l + "\n"; };
  line("# Written by sift run (dem.engine = \"lammps\"); docs/engines.md explains every line.");
  line("units           lj");
  line("atom_style      sphere");
  line("dimension       3");
  line("boundary        p p fm");
  line("newton          on");
  line("comm_modify     vel yes");
  line(s.from_restart ? "read_restart    " + s.start_file : "read_data       " + s.start_file);
  line("pair_style      granular");
  // Pairs of base particles are never computed (excluded below) but need coefficients.
  PairCoeffs bb{base + 1, base + 1, 0, 0, 0, 0, 0};
  for (const PairCoeffs& c : pair_coeffs(p)) {
    if (c.type_j == 0) continue;
    line(fmt::format("pair_coeff      {} {} {}", c.type_i, c.type_j, law(c)));
    if (c.type_i == 1 && c.type_j == base + 1) bb = c;
  }
  line(fmt::format("pair_coeff      3 3 {}", law(bb)));
  line(fmt::format("neighbor        {:.17g} bin", p.skin));
  line("neigh_modify    delay 0 every 1 check yes exclude type 3 3");
  line("group           small type 1");
  line("group           large type 2");
  line("group           flow type 1 2");
  line("group           base type 3");
  line("fix             freeze base freeze");
  line("fix             integrate flow nve/sphere");
  const double g = scene.gravity.norm();
  line(fmt::format("fix             gravity flow gravity {:.17g} vector {:.17g} {:.17g} {:.17g}", g,
                   scene.gravity.x() / g, scene.gravity.y() / g, scene.gravity.z() / g));
  std::string wall_fx = "0", wall_fy = "0", wall_fz = "0";
  if (scene.floor_wall) {
    for (const PairCoeffs& c : pair_coeffs(p)) {
      if (c.type_j != 0) continue;
      const std::string id = c.type_i == 1 ? "floor_small" : "floor_large";
      line(fmt::format("fix             {} {} wall/gran granular {} zplane 0.0 NULL contacts", id,
                       c.type_i == 1 ? "small" : "large", law(c)));
      wall_fx += fmt::format("+f_{}[2]", id);
      wall_fy += fmt::format("+f_{}[3]", id);
      wall_fz += fmt::format("+f_{}[4]", id);
    }
  }
  line("variable        wall_fx atom " + wall_fx);
  line("variable        wall_fy atom " + wall_fy);
  line("variable        wall_fz atom " + wall_fz);
  line(fmt::format("timestep        {:.17g}", p.time_step));
  line("thermo_style    custom step atoms ke");
  line(fmt::format("thermo          {}", std::max<long long>(1, s.steps)));
  // fx ... tqz: the closing half kick, which restore_step_forces takes out of pair/local's forces.
  line(fmt::format("dump            atoms all custom {} {} id type x y z vx vy vz radius mass "
                   "v_wall_fx v_wall_fy v_wall_fz fx fy fz tqx tqy tqz",
                   s.dump_every, s.atoms_dump));
  line("dump_modify     atoms format float %.15g");
  line("compute         P all property/local patom1 patom2 cutoff radius");
  line("compute         F all pair/local dist force fx fy fz p1 p2 p3 p4 p10 p11 p12 cutoff radius");
  line(fmt::format("dump            pairs all local {} {} c_P[1] c_P[2] c_F[1] c_F[2] c_F[3] "
                   "c_F[4] c_F[5] c_F[6] c_F[7] c_F[8] c_F[9] c_F[10] c_F[11] c_F[12]",
                   s.dump_every, s.pairs_dump));
  line("dump_modify     pairs format float %.15g");
  line(fmt::format("run             {}", s.steps));
  // LAMMPS up to late 2021 (Debian 12's 29 Sep 2021 included; lammps/lammps issue 3022) can
  // fail in write_restart with "Neighbor history overflow" when no neighbour list was built
  // since the atoms last moved between boxes: fix neigh/history packs contact counts of a stale
  // atom count. A `run 0` rebuilds the list first. Its setup advances no spring; it does re-cut
  // the springs of contacts over their Coulomb bound with the full-step velocities, as the next
  // segment's setup would anyway. The dumps are closed before it so that it adds no frame.
  line("undump          atoms");
  line("undump          pairs");
  line("run             0 post no");
  line("write_restart   " + s.restart_out);
  return d;
}

}  // namespace sift::coupling::lammps
