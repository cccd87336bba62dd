#pragma once
// The fits of DESIGN §4 on the coarse-grained profiles of one time window:
//   flow depth: z_b and z_s where the cumulative pressure P(z) = int_z^inf rho g cos(theta) dz'
//     reaches (1 - kappa) and kappa of its total (Weinhart et al. 2012, kappa = 0.02);
//   stress fraction f^l = sigma^l_zz / sigma_zz, kinetic fraction f^l_kin = sigma^{k,l}_zz / sum_u
//     sigma^{k,u}_zz;
//   B (eq. 15), in phi-space over the flow: int (f^l - phi^l) dphi^l / int phi^s phi^l dphi^l;
//   B_ls, least squares of f^l - phi^l = B phi^s phi^l over the flow (robust for flat phi^l);
//   B_kin, B_kin_ls likewise from f^l_kin;
//   drag c (eq. 16 without its misprint): int (sigma_zz df^v/dz - beta^v_z) dz /
//     int rho^v (w^v - w) dz; c^s = c^l identically (f^s + f^l = 1, beta^s = -beta^l and
//     sum_v rho^v (w^v - w) = 0), so both are reported as a check of the fields;
//   q = (B / c) g cos(theta), and q_ls from B_ls;
//   w_rel = mean w^l - mean w over the flow (mass-weighted), positive when large particles rise.
#include <span>
#include <vector>

#include "sift/cg/fields.hpp"

namespace sift::fit {

struct FlowDepth {
  double z_b = 0.0, z_s = 0.0;
  double h() const { return z_s - z_b; }
};

// rho: mixture density on nodes z (uniform spacing). Linear interpolation between nodes.
FlowDepth flow_depth(std::span<const double> z, std::span<const double> rho, double kappa);

struct SegregationFit {
  FlowDepth depth;
  double phi_l_mean = 0;   // depth-mean large fraction (mass-weighted)
  double phi_l_range = 0;  // max - min of phi^l over the flow
  double B = 0, B_ls = 0, B_kin = 0, B_kin_ls = 0;
  double c_s = 0, c_l = 0;
  double q = 0, q_ls = 0;
  double w_rel = 0;        // mean w^l - mean w
  double u_mean = 0;       // mass-weighted mean downslope velocity
  double com_l = 0;        // centre of mass of the large particles above z_b
  double com_s = 0;
  // The parts of the ratio estimators, so that several windows can be pooled (a ratio of sums is
  // far steadier than a median of ratios when the denominators are small and noisy):
  // B = B_num / B_den (eq. 15), c = c_num / c_den (eq. 16, large constituent).
  double B_num = 0, B_den = 0, c_num = 0, c_den = 0;
  double phi_s_large = 0;  // <phi^s> weighted by the large particles: w_rel = q phi_s_large
};

// g_normal = g cos(theta) > 0.
SegregationFit fit_fields(const cg::CgFields& f, double g_normal, double kappa = 0.02);

// A fit with standard errors: the estimate from the window's mean fields, the error from the
// scatter of the fits of its blocks (se = sd / sqrt(nb), NaN with fewer than two blocks).
struct WindowFit {
  double t0 = 0, t1 = 0;
  long samples = 0;
  SegregationFit value;
  SegregationFit se;
};

WindowFit fit_window(double t0, double t1, long samples, const cg::CgFields& mean,
                     std::span<const cg::CgFields> blocks, double g_normal, double kappa = 0.02);

// Visits the scalar results by name (B, B_ls, ..., h) for output: f(name, value_member_pointer).
template <class F>
void for_each_scalar(F&& f) {
  f("B", &SegregationFit::B);
  f("B_ls", &SegregationFit::B_ls);
  f("B_kin", &SegregationFit::B_kin);
  f("B_kin_ls", &SegregationFit::B_kin_ls);
  f("c", &SegregationFit::c_l);
  f("c_s", &SegregationFit::c_s);
  f("q", &SegregationFit::q);
  f("q_ls", &SegregationFit::q_ls);
  f("w_rel", &SegregationFit::w_rel);
  f("u_mean", &SegregationFit::u_mean);
  f("phi_l_mean", &SegregationFit::phi_l_mean);
  f("phi_l_range", &SegregationFit::phi_l_range);
  f("com_l", &SegregationFit::com_l);
  f("com_s", &SegregationFit::com_s);
}

}  // namespace sift::fit
