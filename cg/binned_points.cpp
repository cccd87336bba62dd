#include "sift/cg/binned_points.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace sift::cg {

void BinnedPoints::setup_tables(const ProfileGrid& g, long n,
                                const std::array<std::array<std::array<double, powers>, 2>, 3>& pieces,
                                const std::vector<PointFunction>& functions) {
  g_ = g;
  n_ = n;
  cells_ = g.nz + 2 * n;
  channels_ = static_cast<int>(functions.size());
  width_ = (channels_ + 7) / 8 * 8;
  if (width_ > max_width)
    throw std::invalid_argument("BinnedPoints: more than " + std::to_string(max_width) + " channels");
  const auto w = static_cast<std::size_t>(width_);
  sums_.assign(static_cast<std::size_t>(cells_) * powers * w, 0.0);
  below_.assign(w, 0.0);
  step_.assign(w, 0.0);
  table_.assign(static_cast<std::size_t>(2 * n) * powers * w, 0.0);
  // Binomial coefficients C(d, e), d, e < powers.
  double binom[powers][powers] = {};
  for (int d = 0; d < powers; ++d) {
    binom[d][0] = 1.0;
    for (int e = 1; e <= d; ++e) binom[d][e] = binom[d - 1][e - 1] + (e < d ? binom[d - 1][e] : 0.0);
  }
  for (int q = 0; q < channels_; ++q) {
    const int f = static_cast<int>(functions[static_cast<std::size_t>(q)]);
    step_[static_cast<std::size_t>(q)] = f == 0 ? 1.0 : 0.0;
    for (long jj = 0; jj < 2 * n; ++jj) {
      const long j = n - jj;
      const auto& a = pieces[f][j >= 1 ? 1 : 0];
      const double u0 = static_cast<double>(j) * g.dz;
      // F(u0 - x dz) = sum_d a_d (u0 - x dz)^d = sum_e x^e (-dz)^e sum_{d >= e} a_d C(d, e) u0^(d-e).
      double mdz_e = 1.0;
      for (int e = 0; e < powers; ++e) {
        double t = 0.0, u_pow = 1.0;
        for (int d = e; d < powers; ++d) {
          t += a[d] * binom[d][e] * u_pow;
          u_pow *= u0;
        }
        table_[(static_cast<std::size_t>(jj) * powers + e) * w + static_cast<std::size_t>(q)] = t * mdz_e;
        mdz_e *= -g.dz;
      }
    }
  }
}

void BinnedPoints::set_zero() {
  std::fill(sums_.begin(), sums_.end(), 0.0);
  std::fill(below_.begin(), below_.end(), 0.0);
}

namespace {

// The evaluation loop for W channels (a compile-time count, so that the W accumulators of a node
// stay in vector registers through its 2n x 6 table rows).
template <int W>
void evaluate_nodes(long nz, long rows, const double* __restrict sums, const double* __restrict table,
                    const double* __restrict step, double* __restrict run, int channels,
                    const std::vector<double*>& out) {
  constexpr int powers = BinnedPoints::powers;
  for (long k = 0; k < nz; ++k) {
    double a[W];
    for (int q = 0; q < W; ++q) a[q] = step[q] * run[q];
    // Cells k .. k + 2n - 1 (grid cells m = k - n .. k + n - 1) against table rows jj = 0..2n-1.
    const double* __restrict s = sums + static_cast<std::size_t>(k) * powers * W;
    const double* __restrict t = table;
    for (long r = 0; r < rows; ++r, s += W, t += W)
      for (int q = 0; q < W; ++q) a[q] += t[q] * s[q];
    for (int q = 0; q < channels; ++q) out[static_cast<std::size_t>(q)][k] += a[q];
    // Cell k is wholly below node k + 1.
    const double* __restrict s0 = sums + static_cast<std::size_t>(k) * powers * W;
    for (int q = 0; q < W; ++q) run[q] += s0[q];
  }
}

// evaluate_nodes<W> for the W = width among 8, 16, .., max_width.
template <int W = 8>
void evaluate_width(int width, long nz, long rows, const double* sums, const double* table,
                    const double* step, double* run, int channels, const std::vector<double*>& out) {
  if constexpr (W <= BinnedPoints::max_width) {
    if (width == W) return evaluate_nodes<W>(nz, rows, sums, table, step, run, channels, out);
    return evaluate_width<W + 8>(width, nz, rows, sums, table, step, run, channels, out);
  }
}

}  // namespace

void BinnedPoints::evaluate(const std::vector<double*>& out) const {
  std::vector<double> run(below_);  // L-channels: sum of the cells wholly below the node
  evaluate_width(width_, g_.nz, 2 * n_ * powers, sums_.data(), table_.data(), step_.data(),
                 run.data(), channels_, out);
}

}  // namespace sift::cg
