#pragma once
// The uniform finite-volume grid on [0, h]: cell i is [i dz, (i+1) dz], its centre (i + 1/2) dz.
// Unknowns are cell averages, so every comparison with an exact solution uses exact cell averages.
#include <stdexcept>
#include <vector>

namespace sift::continuum {

struct Grid {
  double h = 1.0;
  int cells = 1;

  Grid(double depth, int n) : h(depth), cells(n) {
    if (!(depth > 0.0)) throw std::invalid_argument("Grid: depth h must be > 0");
    if (n < 2) throw std::invalid_argument("Grid: at least 2 cells");
  }
  double dz() const { return h / cells; }
  double face(int i) const { return h * static_cast<double>(i) / cells; }  // i = 0 .. cells
  double centre(int i) const { return (i + 0.5) * dz(); }
  std::vector<double> centres() const {
    std::vector<double> z(cells);
    for (int i = 0; i < cells; ++i) z[i] = centre(i);
    return z;
  }
};

}  // namespace sift::continuum
