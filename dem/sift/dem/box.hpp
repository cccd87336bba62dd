#pragma once
// The chute's box, periodic in x (length) and y (width), open in z, and its minimum image: the
// one formula every caller uses. Positions are wrapped into [0, side) at neighbour-list
// rebuilds and move less than a quarter side between them (FlowReference::Bound::holds), so a
// separation is always within 1.5 sides and one conditional shift finds its nearest image;
// written as a select, it vectorises in the pair loop.
#include <cmath>

namespace sift::dem {

// Squared distance with one fixed contraction, so that every loop that computes it (the pair
// loop's passes, the neighbour search) agrees bit for bit whatever the compiler contracts.
inline double squared_distance(double dx, double dy, double dz) {
  return std::fma(dz, dz, std::fma(dx, dx, dy * dy));
}

struct Box {
  double length = 1, width = 1;

  // The nearest image of a separation d along a periodic side, for |d| < 1.5 side.
  static double nearest(double d, double side) {
    const double half = 0.5 * side;
    return d + (d > half ? -side : (d < -half ? side : 0.0));
  }
  double nearest_x(double dx) const { return nearest(dx, length); }
  double nearest_y(double dy) const { return nearest(dy, width); }
};

}  // namespace sift::dem
