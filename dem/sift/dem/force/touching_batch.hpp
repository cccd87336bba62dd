#pragma once
// The first pass of the pair loop: sweep listed partners, keep the touching ones in a batch of
// contiguous arrays for the law, and reset the springs of the others.
//
// About half of the listed pairs touch, at random, so the sweep is branch-free: every entry is
// written at position n and n advances only for a touching pair. This pass is about a quarter
// of a flowing step's time (it visits every listed pair, the law only the touching half). An
// AVX-512 version (8 partners at a time, gathers of the partners' data, vcompress of the
// touching lanes) was 5-10% slower on AMD Zen 5: the five gathers per 8 partners cost more
// than the scalar loads (docs/performance.md).
#include "sift/dem/box.hpp"
#include "sift/dem/contact/pair_table.hpp"

namespace sift::dem {

// The touching contacts of a few rows, as contiguous arrays. The pair loop fills a batch with
// whole rows while n + max_row <= capacity (no row is longer than max_row). The squared
// distance is not kept: the law's loop recomputes it from (dx, dy, dz) with squared_distance,
// bit for bit, for one store less.
struct ContactBatch {
  static constexpr int capacity = 256;
  int n = 0;
  alignas(64) int i[capacity], j[capacity], k[capacity], type[capacity];
  alignas(64) double dx[capacity], dy[capacity], dz[capacity];
  alignas(64) double sx[capacity], sy[capacity], sz[capacity];  // springs, zero where just made
};

// Inputs of the sweep: positions, radii and species of all particles (the partner may be a
// base particle), the box, and the list's springs.
struct TouchingInputs {
  const double *x, *y, *z, *a;
  const int* s;
  double length, width;
};

// Append the touching partners of row i, slots [k0, k1), to b, and reset the springs of the
// others (multiplied by 0 without a branch). on[k] records touch when on != nullptr.
inline void append_touching(const TouchingInputs& in, int i, int k0, int k1, const int* pj,
                            double* xi_x, double* xi_y, double* xi_z, unsigned char* on,
                            ContactBatch& b) {
  const double xi = in.x[i], yi = in.y[i], zi = in.z[i], ai = in.a[i];
  const int si = in.s[i] * n_species;
  int n = b.n;
  for (int k = k0; k < k1; ++k) {
    const int j = pj[k];
    const double dx = Box::nearest(xi - in.x[j], in.length);
    const double dy = Box::nearest(yi - in.y[j], in.width);
    const double dz = zi - in.z[j];
    const double r2 = squared_distance(dx, dy, dz);
    const double sum = ai + in.a[j];
    const bool touch = r2 < sum * sum;
    const double keep = touch ? 1.0 : 0.0;
    const double hx = xi_x[k] * keep, hy = xi_y[k] * keep, hz = xi_z[k] * keep;
    xi_x[k] = hx;
    xi_y[k] = hy;
    xi_z[k] = hz;
    if (on) on[k] = touch;
    b.i[n] = i, b.j[n] = j, b.k[n] = k, b.type[n] = si + in.s[j];
    b.dx[n] = dx, b.dy[n] = dy, b.dz[n] = dz;
    b.sx[n] = hx, b.sy[n] = hy, b.sz[n] = hz;
    n += touch;
  }
  b.n = n;
}

}  // namespace sift::dem
