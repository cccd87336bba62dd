#include <catch2/catch.hpp>

#include "sift/continuum/schemes/godunov_flux.hpp"
#include "sift/continuum/schemes/reconstruction.hpp"

using namespace sift::continuum;

TEST_CASE("Godunov flux of q phi(1-phi) matches hand-computed Riemann solutions", "[continuum][flux]") {
  const double q = 2.0;
  // Equal states: the flux itself.
  CHECK(godunov_flux(q, 0.3, 0.3) == Approx(2.0 * 0.3 * 0.7));
  // phi_L < phi_R (more large above): for concave F the minimum of the end values (shock).
  CHECK(godunov_flux(q, 0.2, 0.9) == Approx(2.0 * std::min(0.2 * 0.8, 0.9 * 0.1)));
  CHECK(godunov_flux(q, 0.0, 1.0) == 0.0);  // segregated: pure small below pure large
  // phi_L > phi_R spanning 1/2: transonic fan, the maximum q/4.
  CHECK(godunov_flux(q, 0.9, 0.2) == Approx(0.5));
  CHECK(godunov_flux(q, 1.0, 0.0) == Approx(0.5));  // inverse grading: fastest mixing
  // phi_L > phi_R on one side of 1/2: the larger end value.
  CHECK(godunov_flux(q, 0.4, 0.1) == Approx(2.0 * 0.4 * 0.6));
  CHECK(godunov_flux(q, 0.9, 0.6) == Approx(2.0 * 0.6 * 0.4));
  // q < 0 swaps min and max (F convex).
  CHECK(godunov_flux(-q, 0.9, 0.2) == Approx(-2.0 * std::min(0.9 * 0.1, 0.2 * 0.8)));
  CHECK(godunov_flux(-q, 0.2, 0.9) == Approx(-0.5));
}

TEST_CASE("Godunov flux is monotone: non-decreasing in phi_L, non-increasing in phi_R", "[continuum][flux]") {
  for (double q : {1.0, -1.0}) {
    for (int a = 0; a <= 20; ++a) {
      for (int b = 0; b <= 20; ++b) {
        const double l = a / 20.0, r = b / 20.0;
        if (a < 20) CHECK(godunov_flux(q, l + 0.05, r) >= godunov_flux(q, l, r) - 1e-15);
        if (b < 20) CHECK(godunov_flux(q, l, r + 0.05) <= godunov_flux(q, l, r) + 1e-15);
      }
    }
  }
}

TEST_CASE("Reconstructed face values stay between the two adjacent cell values", "[continuum][flux]") {
  const double values[] = {0.0, 0.1, 0.35, 0.5, 0.52, 0.9, 1.0};
  for (double m : values)
    for (double c : values)
      for (double p : values) {
        const double lo = std::min(c, p), hi = std::max(c, p);
        for (double f : {muscl_face<Limiter::minmod>(m, c, p), muscl_face<Limiter::van_leer>(m, c, p),
                         muscl_face<Limiter::mc>(m, c, p), weno3_face(m, c, p)}) {
          CHECK(f >= lo - 1e-15);
          CHECK(f <= hi + 1e-15);
        }
      }
  // Linear data is reproduced exactly by MC and WENO3 (second-order face value).
  CHECK(muscl_face<Limiter::mc>(0.2, 0.3, 0.4) == Approx(0.35));
  CHECK(weno3_face(0.2, 0.3, 0.4) == Approx(0.35).epsilon(1e-9));
  // At an extremum every limiter falls back to first order.
  CHECK(muscl_face<Limiter::van_leer>(0.2, 0.5, 0.3) == 0.5);
}
