// Profiles (piecewise linear through their points, constant beyond their ends), by hand.
#include <catch2/catch.hpp>

#include "sift/continuum/profile_tools.hpp"

using sift::continuum::Profile;

// The summary's "largest q of the file" is the largest the PDE sees on [0, depth]: points
// beyond the depth do not count (they did), an end between two points counts at its
// interpolated value, and a jump's both sides count.
TEST_CASE("profile: largest value of the interpolant on an interval", "[continuum]") {
  const Profile p{{0.0, 0.5, 1.0, 2.0}, {1.0, 3.0, 2.0, 10.0}};
  CHECK(sift::continuum::max_on(p, 0.0, 1.0) == 3.0);
  CHECK(sift::continuum::max_on(p, 0.0, 0.25) == Approx(2.0));    // the interpolant at 0.25
  CHECK(sift::continuum::max_on(p, 0.6, 1.5) == Approx(6.0));     // at 1.5, between 2 and 10
  CHECK(sift::continuum::max_on(p, 3.0, 4.0) == 10.0);            // constant beyond the end
  const Profile jump{{0.0, 0.5, 0.5, 1.0}, {1.0, 1.0, 4.0, 4.0}};
  CHECK(sift::continuum::max_on(jump, 0.0, 0.75) == 4.0);
  const Profile down{{0.0, 0.5, 0.5, 1.0}, {4.0, 4.0, 1.0, 1.0}};
  CHECK(sift::continuum::max_on(down, 0.25, 1.0) == 4.0);
}
