#pragma once
// Contact parameters of every species pair, derived once from the contact duration t_c and the
// normal restitution r_c with the pair's own reduced mass, so that all pairs share t_c and r_c.
//
//   k_n = m_ij (pi^2/t_c^2 + (ln r_c / t_c)^2),   gamma_n = -2 m_ij ln(r_c) / t_c,
//   k_t = (k_t/k_n) k_n,                          gamma_t = (gamma_t/gamma_n) gamma_n,
//
// m_ij = m_i m_j/(m_i + m_j) for two flowing particles and m_ij = m_i (the flowing particle's
// mass) against a fixed base particle or the floor wall. With these, the linear spring-dashpot
// oscillator m_ij x'' + gamma_n x' + k_n x = 0 has damped frequency omega = pi/t_c (so the overlap
// lasts exactly t_c) and rebounds with exp(-gamma_n t_c/(2 m_ij)) = r_c (DESIGN §2; Luding,
// Granular Matter 10 (2008) 235, eqs. 4-6).
#include <array>
#include <cmath>
#include "sift/species.hpp"

#include <stdexcept>
#include <string>

namespace sift::dem {

// The pair table's indices: the species (sift/species.hpp: small, large, base) and, after them,
// the flat floor wall at z = 0.
inline constexpr int wall = base + 1;
inline constexpr int n_species = wall + 1;

struct PairParams {
  double kn = 0.0;     // normal stiffness        [mass / time^2]
  double gn = 0.0;     // normal damping          [mass / time]
  double kt = 0.0;     // tangential stiffness    [mass / time^2]
  double gt = 0.0;     // tangential damping      [mass / time]
  double mu = 0.0;     // Coulomb friction coefficient
  double inv_kt = 0.0; // 1/k_t (0 when k_t = 0), so the loop multiplies instead of divides
};

inline PairParams make_pair_params(double m_ij, double t_c, double r_c, double mu,
                                   double kt_ratio, double gt_ratio) {
  if (!(t_c > 0.0)) throw std::invalid_argument("contact_time must be > 0, got " + std::to_string(t_c));
  if (!(r_c > 0.0 && r_c <= 1.0))
    throw std::invalid_argument("restitution must be in (0, 1], got " + std::to_string(r_c));
  if (!(m_ij > 0.0)) throw std::invalid_argument("reduced mass must be > 0");
  const double lr = std::log(r_c);
  PairParams p;
  p.kn = m_ij * (M_PI * M_PI / (t_c * t_c) + lr * lr / (t_c * t_c));
  p.gn = -2.0 * m_ij * lr / t_c;
  p.kt = kt_ratio * p.kn;
  p.gt = gt_ratio * p.gn;
  p.mu = mu;
  p.inv_kt = p.kt > 0.0 ? 1.0 / p.kt : 0.0;
  return p;
}

// Flat symmetric table indexed by the two species: table(a, b) == table(b, a).
class PairTable {
 public:
  const PairParams& operator()(int a, int b) const { return p_[a * n_species + b]; }
  void set(int a, int b, const PairParams& p) {
    p_[a * n_species + b] = p;
    p_[b * n_species + a] = p;
  }

 private:
  std::array<PairParams, n_species * n_species> p_{};
};

}  // namespace sift::dem
