#pragma once
// Linked cells over the box: periodic in x and y, open in z (the grid spans the particles'
// current z range). Cells are at least as wide as the largest pair cutoff, so every neighbour
// of a particle lies in its own or an adjacent cell.
#include <algorithm>
#include <cmath>
#include <vector>

namespace sift::dem {

struct CellGrid {
  int nx = 1, ny = 1, nz = 1;
  double cx = 1, cy = 1, cz = 1, z0 = 0;

  static CellGrid fit(double length, double width, double z_min, double z_max, double cutoff) {
    CellGrid g;
    g.nx = std::max(1, static_cast<int>(length / cutoff));
    g.ny = std::max(1, static_cast<int>(width / cutoff));
    g.cx = length / g.nx;
    g.cy = width / g.ny;
    g.cz = cutoff;
    g.z0 = z_min;
    g.nz = std::max(1, static_cast<int>((z_max - z_min) / cutoff) + 1);
    return g;
  }
  bool operator==(const CellGrid&) const = default;
  int size() const { return nx * ny * nz; }
  // Cell order: z fastest, x slowest. Particles are sorted by cell and threads own contiguous
  // index ranges, so the ranges are slabs across the chute's long axis: two threads meet at two
  // small y-z planes (the split and the periodic seam), not at one x-y plane as large as the
  // chute's floor, and few pairs cross between them. A cell's z-neighbours are adjacent indices.
  int index(int ix, int iy, int iz) const { return (ix * ny + iy) * nz + iz; }
  // x, y already wrapped into the box.
  int cell(double x, double y, double z) const {
    int ix, iy, iz;
    cell_coords(x, y, z, ix, iy, iz);
    return index(ix, iy, iz);
  }
  // The coordinates of the cell holding (x, y, z), computed without integer divisions (the
  // partner search needs them per row).
  void cell_coords(double x, double y, double z, int& ix, int& iy, int& iz) const {
    ix = std::clamp(static_cast<int>(x / cx), 0, nx - 1);
    iy = std::clamp(static_cast<int>(y / cy), 0, ny - 1);
    iz = std::clamp(static_cast<int>((z - z0) / cz), 0, nz - 1);
  }
  // The distinct cells in x (or y) adjacent to index i: with fewer than 3 cells in a periodic
  // direction, -1 and +1 are the same cell and must be visited once.
  static int adjacent(int i, int n, int out[3]) {
    int m = 0;
    for (int d = -1; d <= 1; ++d) {
      const int k = i + d < 0 ? i + d + n : (i + d >= n ? i + d - n : i + d);  // 0 <= i < n
      if (std::find(out, out + m, k) == out + m) out[m++] = k;
    }
    return m;
  }
};

}  // namespace sift::dem
