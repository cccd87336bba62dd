#pragma once
// Point terms sum_p C_p F(z_k - z_p) at every node k of a profile grid, for F one of a kernel's
// antiderivative L, value l or derivative l', binned instead of evaluated point by point.
//
// Why: evaluated directly, each point costs one kernel evaluation and one axpy per channel over
// the ~2c/dz nodes of its support; on the paper frame that was three quarters of a sample. For a kernel that
// is a polynomial of degree D on each half of its support (Lucy: D = 5) and a cutoff that is a
// whole number n of node spacings, the nodes split every cell [z_m, z_m+1) into no more than one
// polynomial piece per node: with z_p = z_m + x dz (0 <= x < 1) and j = k - m,
//   F(z_k - z_p) = sum_e T_F[j][e] x^e,   T_F[j][e] = coefficient of x^e in F(j dz - x dz),
// using the u > 0 piece for j >= 1, the u <= 0 piece for j <= 0, 0 for j <= -n and (L only) 1 for
// j > n. So a point only adds C_p x^e (D + 1 multiply-adds per channel) to its cell's power sums,
// and each node reads the 2n cells around it once per sample, whatever the number of points.
//
// Round-off: x^e T_F[j][e] ~ (dz/c)^e, so the expansion is as well conditioned as the direct
// evaluation (results agree to a few ulp of the largest term); a point within round-off of a piece
// boundary may take the neighbouring piece, which is continuous there (Lucy: L is C^2, l is C^1).
//
// Channels are numbered by the caller; each has a function (L, l or l') fixed by setup().
// Everything is kept per thread; evaluate() adds the result into the caller's channel arrays.
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "sift/cg/profile_grid.hpp"

namespace sift::cg {

enum class PointFunction : int { antiderivative = 0, value = 1, derivative = 2 };

// Kernels whose halves are polynomials (K::piece, K::degree); applies() adds the grid condition.
template <class K>
concept PolynomialKernel = requires(const K& k) { k.piece(0, 0); K::degree; };

class BinnedPoints {
 public:
  static constexpr int powers = 6;  // x^0..x^5: degree 5 at most
  static constexpr int max_width = 72;  // channels, rounded up to 8 (the sampler uses 50 or 65)

  // Whether binning applies: K has polynomial halves and c / dz is a whole number (to 1e-9).
  template <class K>
  static bool applies(const K& kernel, double dz) {
    if constexpr (PolynomialKernel<K>) {
      const double r = kernel.cutoff() / dz;
      return K::degree < powers && r >= 1.0 && std::abs(r - std::round(r)) <= 1e-9 * r;
    } else {
      return false;
    }
  }

  // Tables for grid g and one function per channel; kept when the previous setup was the same
  // (the DEM loop samples one grid all run long).
  template <PolynomialKernel K>
  void setup(const K& kernel, const ProfileGrid& g, const std::vector<PointFunction>& functions) {
    if (g.k_begin == g_.k_begin && g.nz == g_.nz && g.dz == g_.dz &&
        kernel.cutoff() == cutoff_ && functions == functions_)
      return;
    cutoff_ = kernel.cutoff();
    functions_ = functions;
    std::array<std::array<std::array<double, powers>, 2>, 3> pieces{};
    for (int f = 0; f < 3; ++f)
      for (int side = 0; side < 2; ++side) {
        const auto p = kernel.piece(f, side);
        for (std::size_t n = 0; n < p.size(); ++n) pieces[f][side][n] = p[n];
      }
    setup_tables(g, static_cast<long>(std::llround(kernel.cutoff() / g.dz)), pieces, functions);
  }

  void set_zero();

  // Point at height z with coefficients c[0..N) for channels first..first+N-1 (N fixed at
  // compile time, so that the 6 x N multiply-adds are straight-line vector code).
  template <int N>
  void add(double z, int first, const double* __restrict c) {
    const double m_lattice = std::floor(z / g_.dz);
    const long cell = static_cast<long>(m_lattice) - g_.k_begin + n_;
    if (cell < 0) {  // below every node's support: L = 1 at every node, l = l' = 0
      for (int i = 0; i < N; ++i) below_[static_cast<std::size_t>(first + i)] += c[i];
      return;
    }
    if (cell >= cells_) return;  // above every node's support: all three are 0
    const double x = (z - m_lattice * g_.dz) / g_.dz;
    double* __restrict s = sums_.data() + static_cast<std::size_t>(cell) * powers * width_ + first;
    double xe = 1.0;
    for (int e = 0; e < powers; ++e) {
      for (int i = 0; i < N; ++i) s[i] += xe * c[i];
      s += width_;
      xe *= x;
    }
  }

  // out[q][k] += sum_p C_p F_q(z_k - z_p) for every channel q and node k < nz.
  void evaluate(const std::vector<double*>& out) const;

 private:
  void setup_tables(const ProfileGrid& g, long n,
                    const std::array<std::array<std::array<double, powers>, 2>, 3>& pieces,
                    const std::vector<PointFunction>& functions);

  ProfileGrid g_;
  double cutoff_ = 0.0;
  std::vector<PointFunction> functions_;
  long n_ = 0;       // cutoff / dz
  long cells_ = 0;   // nz + 2n: every cell that reaches a node
  int channels_ = 0;
  int width_ = 0;    // channels rounded up to whole 8-wide vectors
  // Cell sums [cell][e][channel] (cell m of the grid at m + n); the sums of points below every
  // cell (a pure step for L, nothing for l and l'); per channel 1 for L, else 0; and the tables
  // [jj][e][channel] for j = n - jj, jj = 0..2n-1 (the channel's own function in each column).
  std::vector<double> sums_, below_, step_, table_;
};

}  // namespace sift::cg
