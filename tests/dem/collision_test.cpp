// Binary collisions against the closed-form linear spring-dashpot oscillator: for every species
// pair (with its own reduced mass) the overlap lasts t_c and the normal rebound is r_c; oblique
// collisions obey Coulomb's bound |f_t| <= mu |f_n| in both the sticking and sliding regimes.
#include "dem/dem_test_util.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace sift::dem;
using sift::dem::test::add;
using sift::dem::test::empty_box;
using sift::dem::test::radius_of;
using Eigen::Vector3d;

namespace {

DemParams collision_params(double restitution = 0.6, double friction = 0.8) {
  DemParams p;
  p.contact_time = 0.005;
  p.restitution = restitution;
  p.friction = friction;
  p.time_step = p.contact_time / 5000.0;  // resolves the contact: time errors ~ (dt/t_c)
  p.size_ratio = 1.5;
  p.threads = 1;
  return p;
}

struct Measured {
  double duration = 0.0;     // time with overlap > 0, crossings interpolated linearly
  double restitution = 0.0;  // -(normal relative velocity after)/(before)
};

// Particle 0 moves along -z onto partner 1 (a flowing or base particle below it), or onto the
// floor wall when partner_species < 0. Returns the measured overlap duration and rebound.
Measured collide(int species0, int partner_species, double speed) {
  const DemParams p = collision_params();
  const double a0 = radius_of(species0, p.size_ratio);
  Scene s = empty_box();
  const double gap = 2e-4;
  double z_partner = 0.0, reach = a0;
  if (partner_species >= 0) {
    z_partner = 5.0;
    reach = a0 + radius_of(partner_species, p.size_ratio);
    s.floor_wall = false;
  } else {
    s.floor_wall = true;
  }
  const bool partner_flows = partner_species == 0 || partner_species == 1;
  // Flowing particles first, small before large: order the pair accordingly.
  const bool swap = partner_flows && partner_species < species0;
  const Vector3d x0(10, 10, z_partner + reach + gap), v0(0, 0, -speed);
  const Vector3d x1(10, 10, z_partner);
  if (swap) {
    add(s, partner_species, x1);
    add(s, species0, x0, v0);
  } else {
    add(s, species0, x0, v0);
    if (partner_species >= 0) add(s, partner_species, x1);
  }
  const int i0 = swap ? 1 : 0, i1 = swap ? 0 : 1;
  Engine e(p, s);
  auto overlap = [&] {
    const auto x = e.positions();
    const double d = partner_species >= 0 ? (x[i0] - x[i1]).norm() : x[i0].z();
    return reach - d;
  };
  auto vrel = [&] {
    const auto v = e.velocities();
    return partner_flows ? v[i0].z() - v[i1].z() : v[i0].z();
  };
  const double v_before = vrel();
  double t_in = -1.0, t_out = -1.0;
  double prev = overlap(), t_prev = e.time();
  for (int k = 0; k < 20000 && t_out < 0.0; ++k) {
    e.step();
    const double d = overlap();
    if (prev <= 0.0 && d > 0.0) t_in = t_prev + (e.time() - t_prev) * (-prev) / (d - prev);
    if (prev > 0.0 && d <= 0.0) t_out = t_prev + (e.time() - t_prev) * prev / (prev - d);
    prev = d;
    t_prev = e.time();
  }
  REQUIRE(t_in > 0.0);
  REQUIRE(t_out > t_in);
  e.advance(10);
  return {t_out - t_in, -vrel() / v_before};
}

}  // namespace

TEST_CASE("normal collision duration and restitution match t_c and r_c for every pair type",
          "[dem][contact]") {
  struct Pair {
    const char* name;
    int a, b;  // b = -1: the floor wall
  };
  const Pair pairs[] = {{"small-small", 0, 0}, {"small-large", 0, 1}, {"large-large", 1, 1},
                        {"small-base", 0, 2},  {"large-base", 1, 2},  {"small-wall", 0, -1},
                        {"large-wall", 1, -1}};
  const DemParams p = collision_params();
  for (const auto& pr : pairs) {
    for (double speed : {0.1, 1.0}) {
      const Measured m = collide(pr.a, pr.b, speed);
      INFO(pr.name << " at speed " << speed << ": duration " << m.duration << ", restitution "
                   << m.restitution);
      CHECK(m.duration / p.contact_time == Approx(1.0).epsilon(1e-3));
      CHECK(m.restitution / p.restitution == Approx(1.0).epsilon(1e-3));
    }
  }
}

TEST_CASE("pair table gives every pair the same t_c and r_c with its own reduced mass",
          "[dem][contact]") {
  const DemParams p = collision_params();
  Scene s = empty_box();
  add(s, 0, Vector3d(5, 5, 5));
  Engine e(p, s);
  const double m_l = std::pow(p.size_ratio, 3);
  const double m_ij[4][4] = {{0.5, m_l / (1 + m_l), 1.0, 1.0},
                             {m_l / (1 + m_l), 0.5 * m_l, m_l, m_l}};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 4; ++b) {
      const auto& q = e.pair_table()(a, b);
      const double m = m_ij[a][b];
      const double omega = std::sqrt(q.kn / m - std::pow(q.gn / (2 * m), 2));
      CHECK(M_PI / omega == Approx(p.contact_time).epsilon(1e-12));
      CHECK(std::exp(-q.gn / (2 * m) * M_PI / omega) == Approx(p.restitution).epsilon(1e-12));
      CHECK(q.kt == Approx(2.0 / 7.0 * q.kn).epsilon(1e-14));
      CHECK(q.gt == Approx(q.gn).epsilon(1e-14));
      CHECK(e.pair_table()(b, a).kn == q.kn);
    }
}

namespace {

struct Oblique {
  double max_ratio = 0.0;       // max over contact steps of |f_t| / (mu |f_n|)
  int contact_steps = 0, sliding_steps = 0;
  std::vector<double> ratio;    // per contact step
  double vt_before = 0.0, vt_after = 0.0;  // tangential velocity of the contact point (x)
  double vn_before = 0.0, vn_after = 0.0;
  long long contact_rebuilds = 0;  // neighbour-list builds while the two touched
};

// Two small particles, the upper one moving down (speed vn) and sideways (vt); a fixed skin.
Oblique oblique(double restitution, double mu, double vn, double vt, double skin = 0.2) {
  DemParams p = collision_params(restitution, mu);
  p.time_step = p.contact_time / 2000.0;
  p.skin = skin;
  p.adaptive_skin = false;
  Scene s = empty_box();
  add(s, 0, Vector3d(10, 10, 6.0002), Vector3d(vt, 0, -vn));
  add(s, 0, Vector3d(10, 10, 5.0));
  Engine e(p, s);
  e.set_record_contacts(true);
  Oblique out;
  // Contact-point velocity along x: v_x - a w_y for the upper (contact below it), opposite for
  // the lower one (the normal stays within ~1e-3 rad of e_z during the short contact).
  auto vt_contact = [&] {
    const auto v = e.velocities();
    const auto w = e.angular_velocities();
    return (v[0].x() - 0.5 * w[0].y()) - (v[1].x() + 0.5 * w[1].y());
  };
  auto vn_rel = [&] {
    const auto v = e.velocities();
    return v[0].z() - v[1].z();
  };
  out.vt_before = vt_contact();
  out.vn_before = vn_rel();
  bool touched = false, done = false;
  for (int k = 0; k < 20000 && !done; ++k) {
    const long long builds = e.rebuild_count();
    e.step();
    int n = 0;
    e.for_each_contact([&](int i, int j, const Vector3d& f, const Vector3d& c) {
      ++n;
      const auto x = e.positions();
      const Vector3d nrm = (x[i] - x[j]).normalized();
      // The contact point lies between the centres, the same for both.
      CHECK((c - x[i]).norm() < 0.5);
      CHECK((c - x[j]).norm() < 0.5);
      const double fn = f.dot(nrm);
      const double ft = (f - fn * nrm).norm();
      const double ratio = ft / (mu * std::fabs(fn));
      out.max_ratio = std::max(out.max_ratio, ratio);
      out.ratio.push_back(ratio);
      ++out.contact_steps;
      if (ratio > 1.0 - 1e-9) ++out.sliding_steps;
    });
    if (n > 0) touched = true;
    if (n > 0) out.contact_rebuilds += e.rebuild_count() - builds;
    if (touched && n == 0) done = true;
  }
  REQUIRE(done);
  out.vt_after = vt_contact();
  out.vn_after = vn_rel();
  return out;
}

}  // namespace

TEST_CASE("oblique sticking collision: Coulomb bound holds and, undamped, the tangential "
          "contact velocity reverses",
          "[dem][contact]") {
  // With k_t = 2/7 k_n and I = 2/5 m a^2 the tangential and normal oscillations share one
  // frequency; undamped and sticking, f_t/f_n = (2/7) v_t/v_n stays below mu the whole contact.
  // Slow, so that the lever arm a - delta/2 differs from a by only ~1e-4 (it detunes the two
  // oscillations slightly; then f_t outlives f_n by a step or two at the very end).
  const Oblique o = oblique(1.0, 0.5, 0.1, 0.1);
  INFO("max |f_t|/(mu|f_n|) = " << o.max_ratio << ", sliding " << o.sliding_steps << " of "
                                << o.contact_steps);
  CHECK(o.max_ratio <= 1.0 + 1e-12);
  CHECK(o.ratio[o.ratio.size() / 2] == Approx(2.0 / 7.0 / 0.5).epsilon(1e-3));
  CHECK(o.sliding_steps <= 2);
  CHECK(o.vt_after / o.vt_before == Approx(-1.0).epsilon(2e-3));
  CHECK(o.vn_after / o.vn_before == Approx(-1.0).epsilon(2e-3));
}

TEST_CASE("oblique sliding collision: |f_t| = mu |f_n| while sliding, Coulomb impulse",
          "[dem][contact]") {
  for (double restitution : {1.0, 0.6}) {
    const double mu = 0.1;
    const Oblique o = oblique(restitution, mu, 0.1, 0.1);
    INFO("restitution " << restitution << ": max ratio " << o.max_ratio << ", sliding "
                        << o.sliding_steps << " of " << o.contact_steps);
    CHECK(o.max_ratio <= 1.0 + 1e-12);
    CHECK(o.sliding_steps >= o.contact_steps - 2);
    // Sliding all along and, undamped, f_n >= 0 throughout: tangential impulse = mu x normal
    // impulse, and the contact point's tangential velocity changes by 7/2 of the centre-of-mass
    // share (I = 2/5 m a^2). (With damping f_n turns tensile near the end, where mu |f_n| still
    // resists sliding, so the impulse exceeds mu J_n: not compared.)
    if (restitution == 1.0) {
      const double dvn = o.vn_after - o.vn_before;
      const double dvt = o.vt_after - o.vt_before;
      CHECK(-dvt == Approx(3.5 * mu * std::fabs(dvn)).epsilon(2e-3));
    }
  }
}

TEST_CASE("the lever arm of the surface velocity: DESIGN §2's contact point, or LAMMPS's radius",
          "[dem][contact]") {
  // A small particle spinning about y, at rest otherwise, pressed delta into (a) the floor wall
  // and (b) a fixed base particle below it, and (c) a large flowing particle spinning the other
  // way below it: the forces of the starting state have no spring yet (no time has passed, so
  // xi = 0, as in LAMMPS's setup), so f_t = -gamma_t v_t with v_t = -(u_i w_i + u_j w_j) x n.
  // u = a - delta/2 (contact point) or a (lammps; the torque keeps a - delta/2 for pairs).
  // gamma_t by hand from t_c, r_c and the pair's mass.
  DemParams p = collision_params();
  p.friction = 1e3;  // no sliding: the spring's force is the whole tangential force
  const double delta = 0.04, w = 2.0, wl = -1.5, a = 0.5, al = 0.75;
  const double lr = std::log(p.restitution), tc = p.contact_time;
  auto gamma_t = [&](double m) { return p.tangential_damping_ratio * (-2.0 * m * lr / tc); };
  const double m_l = std::pow(p.size_ratio, 3), m_sl = m_l / (1.0 + m_l);
  for (const LeverArm lever : {LeverArm::contact_point, LeverArm::lammps}) {
    p.lever_arm = lever;
    const double u = lever == LeverArm::lammps ? a : a - 0.5 * delta;
    const double ul = lever == LeverArm::lammps ? al : al - 0.5 * delta;
    INFO((lever == LeverArm::lammps ? "lammps" : "contact"));
    // (a) the floor wall: n = e_z, v_t = -(u w e_y) x e_z = -u w e_x.
    {
      Scene s = empty_box();
      s.floor_wall = true;
      add(s, 0, Vector3d(10, 10, a - delta), Vector3d::Zero(), Vector3d(0, w, 0));
      const Engine e(p, s);
      CHECK(e.forces()[0].x() == Approx(gamma_t(1.0) * u * w).epsilon(1e-12));
    }
    // (b) a fixed base particle below: the same, with the flowing particle's mass.
    {
      Scene s = empty_box();
      add(s, 0, Vector3d(10, 10, 5 + 2 * a - delta), Vector3d::Zero(), Vector3d(0, w, 0));
      add(s, 2, Vector3d(10, 10, 5));
      const Engine e(p, s);
      CHECK(e.forces()[0].x() == Approx(gamma_t(1.0) * u * w).epsilon(1e-12));
    }
    // (c) a large flowing particle below, spinning at wl: v_t = -(u w + ul wl) e_x, reduced mass.
    {
      Scene s = empty_box();
      add(s, 0, Vector3d(10, 10, 5 + a + al - delta), Vector3d::Zero(), Vector3d(0, w, 0));
      add(s, 1, Vector3d(10, 10, 5), Vector3d::Zero(), Vector3d(0, wl, 0));
      const Engine e(p, s);
      CHECK(e.forces()[0].x() == Approx(gamma_t(m_sl) * (u * w + ul * wl)).epsilon(1e-12));
      CHECK(e.forces()[1].x() == Approx(-gamma_t(m_sl) * (u * w + ul * wl)).epsilon(1e-12));
    }
  }
}

TEST_CASE("tangential springs survive the neighbour list's rebuilds in mid-contact",
          "[dem][contact]") {
  // The sticking collision again, with a skin so small that the list is rebuilt every few steps
  // of the contact. Each rebuild re-sorts the particles and carries the springs across
  // (Engine::save_springs, restore_springs): a spring lost or put in the wrong slot resets the
  // tangential force, and the contact velocity no longer reverses as with the lasting list.
  const Oblique lasting = oblique(1.0, 0.5, 0.1, 0.1);
  const Oblique rebuilt = oblique(1.0, 0.5, 0.1, 0.1, 1e-5);
  INFO("builds in contact: " << lasting.contact_rebuilds << " and " << rebuilt.contact_rebuilds);
  CHECK(lasting.contact_rebuilds == 0);
  CHECK(rebuilt.contact_rebuilds >= 20);
  REQUIRE(rebuilt.contact_steps == lasting.contact_steps);
  CHECK(rebuilt.vt_after / rebuilt.vt_before ==
        Approx(lasting.vt_after / lasting.vt_before).epsilon(1e-9));
  CHECK(rebuilt.vn_after / rebuilt.vn_before ==
        Approx(lasting.vn_after / lasting.vn_before).epsilon(1e-9));
  for (std::size_t k = 0; k < rebuilt.ratio.size(); k += 50)
    CHECK(rebuilt.ratio[k] == Approx(lasting.ratio[k]).epsilon(1e-9));
}
