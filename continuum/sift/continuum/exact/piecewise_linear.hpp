#pragma once
// A function that is linear on each of consecutive pieces [a, b] of [0, 1]: the form of the
// hyperbolic solutions A and B (pure layers, a uniform core, rarefaction fans). Its cell averages
// are exact, however a shock cuts a cell.
#include <algorithm>
#include <vector>

namespace sift::continuum::exact {

struct LinearPiece {
  double a, b;    // a <= b
  double c0, c1;  // value c0 + c1 z
};

class PiecewiseLinear {
 public:
  void add(double a, double b, double c0, double c1) {
    if (b > a) pieces_.push_back({a, b, c0, c1});
  }
  double value(double z) const {
    for (const auto& p : pieces_)
      if (z <= p.b) return p.c0 + p.c1 * z;
    return pieces_.empty() ? 0.0 : pieces_.back().c0 + pieces_.back().c1 * z;
  }
  // Average over [lo, hi], lo < hi, inside the covered range.
  double average(double lo, double hi) const {
    double integral = 0.0;
    for (const auto& p : pieces_) {
      const double a = std::max(lo, p.a), b = std::min(hi, p.b);
      if (b > a) integral += (b - a) * (p.c0 + p.c1 * 0.5 * (a + b));
    }
    return integral / (hi - lo);
  }
  // phi^l = 1 - phi^s is again piecewise linear.
  PiecewiseLinear complement() const {
    PiecewiseLinear out;
    for (const auto& p : pieces_) out.add(p.a, p.b, 1.0 - p.c0, -p.c1);
    return out;
  }
  const std::vector<LinearPiece>& pieces() const { return pieces_; }

 private:
  std::vector<LinearPiece> pieces_;
};

}  // namespace sift::continuum::exact
