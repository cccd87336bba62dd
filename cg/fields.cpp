#include "sift/cg/fields.hpp"

#include <Eigen/Core>

namespace sift::cg {

void ConstituentFields::resize(std::size_t nz) {
  rho.assign(nz, 0.0);
  phi.assign(nz, 0.0);
  velocity.assign(3 * nz, 0.0);
  kinetic_stress.assign(9 * nz, 0.0);
  contact_stress.assign(9 * nz, 0.0);
  stress.assign(9 * nz, 0.0);
  beta.assign(3 * nz, 0.0);
}

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

void put(std::vector<double>& out, std::size_t k, const Vector3d& v) {
  for (int a = 0; a < 3; ++a) out[3 * k + a] = v[a];
}
void put(std::vector<double>& out, std::size_t k, const Matrix3d& t) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) out[9 * k + 3 * a + b] = t(a, b);
}

Matrix3d second_moment(const Moments& m, int v, long k) {
  const double xx = m.at(Moments::m2(v, 0), k), yy = m.at(Moments::m2(v, 1), k),
               zz = m.at(Moments::m2(v, 2), k), xy = m.at(Moments::m2(v, 3), k),
               xz = m.at(Moments::m2(v, 4), k), yz = m.at(Moments::m2(v, 5), k);
  Matrix3d t;
  t << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return t;
}

}  // namespace

CgFields derive_fields(const Moments& m) {
  const long nz = m.grid.nz;
  const auto n = static_cast<std::size_t>(nz);
  CgFields out;
  out.z = m.grid.nodes();
  for (auto& p : out.part) p.resize(n);
  out.mixture.resize(n);
  out.diffusive_stress.assign(9 * n, 0.0);

  for (long k = 0; k < nz; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    double rho = 0.0;
    Vector3d p = Vector3d::Zero();
    Matrix3d m2 = Matrix3d::Zero(), sc = Matrix3d::Zero(), pp_partial = Matrix3d::Zero();
    double rho_v[2];
    for (int v = 0; v < 2; ++v) {
      ConstituentFields& f = out.part[v];
      const double r = m.at(Moments::rho(v), k);
      const Vector3d pv(m.at(Moments::p(v, 0), k), m.at(Moments::p(v, 1), k),
                        m.at(Moments::p(v, 2), k));
      const Matrix3d m2v = second_moment(m, v, k);
      Matrix3d scv;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) scv(a, b) = m.at(Moments::sigma_c(v, a, b), k);
      Vector3d vel = Vector3d::Zero();
      Matrix3d sk = Matrix3d::Zero();
      if (r > 0.0) {
        vel = pv / r;
        const Matrix3d ppv = pv * vel.transpose();
        sk = m2v - ppv;
        pp_partial += ppv;
      }
      f.rho[kk] = r;
      put(f.velocity, kk, vel);
      put(f.kinetic_stress, kk, sk);
      put(f.contact_stress, kk, scv);
      put(f.stress, kk, Matrix3d(sk + scv));
      rho_v[v] = r;
      rho += r;
      p += pv;
      m2 += m2v;
      sc += scv;
    }
    const Vector3d beta_s(m.at(Moments::beta_s(0), k), m.at(Moments::beta_s(1), k),
                          m.at(Moments::beta_s(2), k));
    put(out.part[small].beta, kk, beta_s);
    put(out.part[large].beta, kk, Vector3d(-beta_s));

    ConstituentFields& mix = out.mixture;
    Vector3d vel = Vector3d::Zero();
    Matrix3d sk = Matrix3d::Zero(), diff = Matrix3d::Zero();
    if (rho > 0.0) {
      vel = p / rho;
      const Matrix3d pp = p * vel.transpose();
      sk = m2 - pp;
      diff = pp_partial - pp;
      for (int v = 0; v < 2; ++v) out.part[v].phi[kk] = rho_v[v] / rho;
      mix.phi[kk] = 1.0;
    }
    mix.rho[kk] = rho;
    put(mix.velocity, kk, vel);
    put(mix.kinetic_stress, kk, sk);
    put(mix.contact_stress, kk, sc);
    put(mix.stress, kk, Matrix3d(sk + sc));
    put(out.diffusive_stress, kk, diff);
  }
  return out;
}

CgFields coarse_grain(const Frame& frame, const CgParams& params, const ProfileGrid& g) {
  Moments m;
  sample_moments(frame, params, g, m, false);
  return derive_fields(m);
}

CgGradients coarse_grain_gradients(const Frame& frame, const CgParams& params,
                                   const ProfileGrid& g) {
  Moments m;
  sample_moments(frame, params, g, m, true);
  CgGradients out;
  out.z = g.nodes();
  const auto n = static_cast<std::size_t>(g.nz);
  for (int v = 0; v < 2; ++v) {
    out.momentum_dz[v].assign(3 * n, 0.0);
    out.contact_stress_dz[v].assign(3 * n, 0.0);
    for (std::size_t k = 0; k < n; ++k)
      for (int a = 0; a < 3; ++a) {
        out.momentum_dz[v][3 * k + a] = m.at(Moments::dp(v, a), static_cast<long>(k));
        out.contact_stress_dz[v][3 * k + a] = m.at(Moments::dsigma_c(v, a), static_cast<long>(k));
      }
  }
  return out;
}

}  // namespace sift::cg
