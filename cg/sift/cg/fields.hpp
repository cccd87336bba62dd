#pragma once
// Coarse-grained fields of a chute as z-profiles (DESIGN §3), per constituent and for the mixture,
// in the /cg layout of DESIGN §8: flat row-major arrays of nz, nz x 3 or nz x 3 x 3 values.
// Tensors are [alpha][beta] = sum f_alpha b_beta psi: alpha the force component, beta the branch
// component; stress is positive in compression.
//
// All fields derive from the linear moments (moments.hpp):
//   phi^v = rho^v / rho,   V^v = p^v / rho^v,
//   sigma^{k,v} = M2^v - p^v (x) p^v / rho^v   (= sum m v' (x) v' phi_i with v' = v - V^v),
//   sigma^k     = M2 - p (x) p / rho           (mixture velocity V),
//   diffusive   = sum_v p^v (x) p^v / rho^v - p (x) p / rho = sum_v rho^v (V^v - V) (x) (V^v - V),
// so that sum_v sigma^{k,v} + diffusive = sigma^k to round-off. For a time average the moments
// are averaged first: V is mass-weighted and sigma^k includes the velocity fluctuations in time.
// Where rho^v = 0 (no particle of v within a cutoff), phi^v, V^v and sigma^{k,v} are 0.
#include <array>
#include <string>
#include <vector>

#include "sift/cg/frame.hpp"
#include "sift/cg/moments.hpp"
#include "sift/cg/profile_grid.hpp"
#include "sift/cg/cg_params.hpp"

namespace sift::cg {

struct ConstituentFields {
  std::vector<double> rho;             // nz
  std::vector<double> phi;             // nz (mixture: 1 where rho > 0)
  std::vector<double> velocity;        // nz x 3
  std::vector<double> kinetic_stress;  // nz x 3 x 3
  std::vector<double> contact_stress;  // nz x 3 x 3
  std::vector<double> stress;          // nz x 3 x 3, kinetic + contact
  std::vector<double> beta;            // nz x 3 (mixture: 0)

  void resize(std::size_t nz);
};

struct CgFields {
  std::vector<double> z;                  // nz node heights
  std::array<ConstituentFields, 2> part;  // [small], [large]
  ConstituentFields mixture;
  std::vector<double> diffusive_stress;   // nz x 3 x 3, sum_v rho^v (V^v - V) (x) (V^v - V)

  // Doubles per node of all the above: z, three constituents of 35, the diffusive stress.
  static constexpr int values_per_node = 1 + 3 * (1 + 1 + 3 + 9 + 9 + 9 + 3) + 9;

  std::size_t nz() const { return z.size(); }
};

// Analytic z-derivatives at the nodes, for the balance identities:
//   momentum_dz[v]        d p^v / dz            (nz x 3)
//   contact_stress_dz[v]  d sigma^{c,v}_{alpha z} / dz  (nz x 3), the kernel difference between the
//                         ends of each line, divided by b_z and times b_z: sum f (l(z-c) - l(z-z_i)).
struct CgGradients {
  std::vector<double> z;
  std::array<std::vector<double>, 2> momentum_dz;
  std::array<std::vector<double>, 2> contact_stress_dz;
};

// Fields from moments (of one frame, or means over samples).
CgFields derive_fields(const Moments& m);

// Instantaneous fields of one frame on grid g (make_grid(params, frame) for the default range).
CgFields coarse_grain(const Frame& frame, const CgParams& params, const ProfileGrid& g);
CgGradients coarse_grain_gradients(const Frame& frame, const CgParams& params,
                                   const ProfileGrid& g);

// Visits every field with its /cg name (rho, rho_s, rho_l, phi..., velocity..., kinetic_stress...,
// contact_stress..., stress..., beta..., diffusive_stress), its components per node (1, 3 or 9)
// and its data: f(const std::string& name, int components, const std::vector<double>& data).
template <class F>
void for_each_field(const CgFields& c, F&& f) {
  const ConstituentFields* parts[3] = {&c.mixture, &c.part[0], &c.part[1]};
  const char* suffix[3] = {"", "_s", "_l"};
  for (int n = 0; n < 3; ++n) {
    const ConstituentFields& p = *parts[n];
    const std::string s = suffix[n];
    f("rho" + s, 1, p.rho);
    f("phi" + s, 1, p.phi);
    f("velocity" + s, 3, p.velocity);
    f("kinetic_stress" + s, 9, p.kinetic_stress);
    f("contact_stress" + s, 9, p.contact_stress);
    f("stress" + s, 9, p.stress);
    f("beta" + s, 3, p.beta);
  }
  f(std::string("diffusive_stress"), 9, c.diffusive_stress);
}

// The same walk with mutable data (used to form standard errors field by field).
template <class F>
void for_each_field_mut(CgFields& c, F&& f) {
  ConstituentFields* parts[3] = {&c.mixture, &c.part[0], &c.part[1]};
  for (ConstituentFields* p : parts)
    for (std::vector<double>* v : {&p->rho, &p->phi, &p->velocity, &p->kinetic_stress,
                                   &p->contact_stress, &p->stress, &p->beta})
      f(*v);
  f(c.diffusive_stress);
}

}  // namespace sift::cg
