#pragma once
// C. Steady state with diffusion (Gray & Chugunov 2006), scaled variables, Pe = q h / D > 0 and
// phi0 the mean SMALL fraction. Written for phi^l it is a logistic function,
//   phi^l(z) = 1 / (1 + exp(-(ln c + Pe z))),  c = (e^{(1-phi0) Pe} - 1) e^{-Pe} / (1 - e^{-phi0 Pe}),
// whose antiderivative ln(1 + e^{ln c + Pe z}) / Pe gives exact cell averages. Everything is
// evaluated through logs, log1p and expm1, so it holds from Pe -> 0 to Pe = 1e6 without overflow
// or cancellation.
namespace sift::continuum::exact {

class SteadyDiffusive {
 public:
  SteadyDiffusive(double peclet, double phi0_small);
  double phi_large(double z) const;
  double average_large(double a, double b) const;  // a < b

 private:
  double Pe_;
  double log_c_;
  double constant_ = -1.0;  // >= 0: phi^l is this constant (phi0 = 0 or 1, or Pe = 0)
};

// logistic(x) = 1/(1 + e^{-x}) and softplus(x) = ln(1 + e^x), overflow-free.
double logistic(double x);
double softplus(double x);

}  // namespace sift::continuum::exact
