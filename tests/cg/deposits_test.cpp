// What a particle and a contact deposit (deposits.hpp), against DESIGN §3 worked out by hand:
// which lines each partner kind gives, their branches, forces and ends, and beta^s.
#include <Eigen/Core>
#include <catch2/catch.hpp>

#include "sift/cg/deposits.hpp"

using namespace sift::cg;
using sift::small, sift::large, sift::base;
using Kind = ContactDeposit::Kind;
using V = Eigen::Vector3d;

namespace {

// Area 4, periodic in x with L_x = 10: small 0 at (1, 0, 2), large 1 at (2, 0, 3), base 2 at
// (1, 0, 0.5), small 3 at (9.5, 0, 2) (its partner 0 is across the periodic side).
Frame frame() {
  Frame f;
  f.area = 4.0;
  f.length_x = 10.0;
  for (const auto& [r, s] : {std::pair{V(1, 0, 2), small}, std::pair{V(2, 0, 3), large},
                             std::pair{V(1, 0, 0.5), base}, std::pair{V(9.5, 0, 2), small}}) {
    f.position.push_back(r);
    f.velocity.push_back(V::Zero());
    f.radius.push_back(s == large ? 0.75 : 0.5);
    f.mass.push_back(1.0);
    f.species.push_back(s);
  }
  return f;
}

Contact contact(int i, int j, const V& force, const V& point) {
  Contact c;
  c.i = i;
  c.j = j;
  c.force = force;
  c.point = point;
  return c;
}

}  // namespace

TEST_CASE("deposits: a particle deposits m, m u and m u u per unit area", "[cg]") {
  const auto w = particle_deposit(0.5, V(1, 2, -3));
  const double expect[10] = {0.5, 0.5, 1.0, -1.5, 0.5, 2.0, 4.5, 1.0, -1.5, -3.0};
  for (int q = 0; q < 10; ++q) CHECK(w[q] == expect[q]);
}

TEST_CASE("deposits: a small-large contact is two lines to the contact point and beta^s = f_s", "[cg]") {
  const Frame f = frame();
  const V F(4, 0, -8), c(1.4, 0, 2.4);
  for (const bool small_first : {true, false}) {
    INFO("i is " << (small_first ? "small" : "large"));
    const Contact ct = small_first ? contact(0, 1, F, c) : contact(1, 0, -F, c);
    const ContactDeposit d = contact_deposit(ct, f, StressSplit::branch, 1.0 / f.area);
    REQUIRE(d.kind == Kind::interspecies);
    CHECK(d.z_contact == 2.4);
    // The force on the small particle is F either way; per unit area F/4.
    CHECK(d.beta_s.isApprox(V(1, 0, -2)));
    for (const ContactLine& l : d.line) {
      CHECK(l.end == ContactLine::at_contact_point);
      CHECK(l.z_end == 2.4);
      const V r = f.position[l.start];
      CHECK(l.b.isApprox(r - c));
      CHECK(l.z_start == r.z());
      // Each line carries the force on its own start particle.
      CHECK(l.f.isApprox(l.v == small ? V(1, 0, -2) : V(-1, 0, 2)));
      CHECK(l.v == f.species[l.start]);
    }
  }
}

TEST_CASE("deposits: the equal split gives each constituent half of the line between the centres", "[cg]") {
  const Frame f = frame();
  const ContactDeposit d =
      contact_deposit(contact(1, 0, V(-4, 0, 8), V(1.4, 0, 2.4)), f, StressSplit::equal, 0.25);
  REQUIRE(d.kind == Kind::interspecies_equal);
  CHECK(d.line[0].v == large);
  CHECK(d.line[1].v == small);
  for (const ContactLine& l : d.line) {
    CHECK(l.start == 1);
    CHECK(l.end == 0);
    CHECK(l.b.isApprox(V(1, 0, 1)));        // r_1 - r_0
    CHECK(l.f.isApprox(V(-0.5, 0, 1)));     // half the force on 1, per unit area
    CHECK(l.z_start == 3.0);
    CHECK(l.z_end == 2.0);
  }
  CHECK(d.beta_s.isApprox(V(0.5, 0, -1)));  // half the force on the small one, at each centre
}

TEST_CASE("deposits: wall partners give one extended line, base-base gives nothing", "[cg]") {
  const Frame f = frame();
  // Base particle listed first: the flowing particle's line, with the force on it (-F).
  const V F(0, 1, -4), c(1, 0, 1.25);
  ContactDeposit d = contact_deposit(contact(2, 0, F, c), f, StressSplit::branch, 0.25);
  REQUIRE(d.kind == Kind::wall);
  CHECK(d.line[0].start == 0);
  CHECK(d.line[0].v == small);
  CHECK(d.line[0].f.isApprox(V(0, -0.25, 1)));
  CHECK(d.line[0].b.isApprox(V(0, 0, 0.75)));
  CHECK(d.beta_s.isZero());

  d = contact_deposit(contact(0, Contact::floor_wall, V(0, 0, 2), V(1, 0, -0.1)), f,
                      StressSplit::equal, 0.25);
  REQUIRE(d.kind == Kind::wall);
  CHECK(d.line[0].f.isApprox(V(0, 0, 0.5)));
  CHECK(d.z_contact == -0.1);

  CHECK(contact_deposit(contact(2, 2, F, c), f, StressSplit::branch, 0.25).kind == Kind::none);
  CHECK(contact_deposit(contact(2, Contact::floor_wall, F, c), f, StressSplit::branch, 0.25).kind ==
        Kind::none);
}

TEST_CASE("deposits: branch vectors are taken to the nearest periodic image", "[cg]") {
  const Frame f = frame();
  // Particles 3 (x = 9.5) and 0 (x = 1) touch across x = 10: their contact point, in 0's image,
  // is at x = 0.25, which is 0.75 from 0 and -0.75 (not 9.25) from 3.
  const ContactDeposit d =
      contact_deposit(contact(3, 0, V(1, 0, 0), V(0.25, 0, 2)), f, StressSplit::branch, 1.0);
  REQUIRE(d.kind == Kind::same_species);
  CHECK(d.line[0].b.isApprox(V(-0.75, 0, 0)));
  CHECK(d.line[1].b.isApprox(V(0.75, 0, 0)));
  CHECK(d.beta_s.isZero());
}
