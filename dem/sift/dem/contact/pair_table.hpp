#pragma once
// A contact law's parameters for every species pair, in a flat symmetric table indexed by the
// two species: table(a, b) == table(b, a). The table does not know what a law's parameters are
// (Law::Params); the pair loop gathers the entry of each contact's pair type from data().
#include <array>

#include "sift/species.hpp"

namespace sift::dem {

// The pair table's indices: the species (sift/species.hpp: small, large, base) and, after them,
// the flat floor wall at z = 0.
inline constexpr int wall = base + 1;
inline constexpr int n_species = wall + 1;

template <class Params>
class PairTable {
 public:
  const Params& operator()(int a, int b) const { return p_[a * n_species + b]; }
  void set(int a, int b, const Params& p) {
    p_[a * n_species + b] = p;
    p_[b * n_species + a] = p;
  }
  // Entry a * n_species + b is the pair (a, b).
  const Params* data() const { return p_.data(); }

 private:
  std::array<Params, n_species * n_species> p_{};
};

}  // namespace sift::dem
