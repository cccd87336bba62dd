#pragma once
// The periodic bidisperse chute (DESIGN §2): a rough base of fixed small particles placed by
// random sequential addition (RSA) on z = 0, and the flowing mixture placed as a loose random
// packing (RSA in 3D) above it, all deterministic from the seed.
#include "sift/dem/dem_params.hpp"
#include "sift/dem/rng.hpp"
#include "sift/dem/scene/scene.hpp"

#include <string>
#include <vector>

namespace sift::dem {

// Area fraction at which random sequential addition of equal discs jams (Feder 1980; Hinrichsen,
// Feder & Jossang 1986): base_coverage is the base's area fraction relative to it.
inline constexpr double rsa_jamming_area_fraction = 0.5472;

// Volume fraction at which 3D random sequential addition of equal spheres jams (Torquato,
// Uche & Stillinger 2006); the thicker base fills to base_coverage of it, and the flowing
// packing's fill_fraction must stay clear of it (at most max_fill_fraction).
inline constexpr double rsa_jamming_volume_fraction = 0.38;
inline constexpr double max_fill_fraction = 0.35;

// The number of base particles the scene places (the RSA target; RSA may fall a few short).
long long base_particle_target(const DemParams& p);

// The scene's preconditions, as messages naming the DemParams field ("" when p is valid): what
// make_chute_scene and Engine would otherwise refuse at run time. The case reader turns each
// into a case-file rule.
struct ScenePrecondition {
  const char* field;    // e.g. "length"
  std::string problem;  // what is wrong
  std::string allowed;  // what is allowed
  double length_bound = 0.0;  // > 0: the bound in `allowed` is this length (d_s), for messages in
                              // the case's units
  double time_bound = 0.0;    // > 0: likewise a time (sqrt(d_s/g))
  // A rule of running sift's engine (its time step's stability, contacts stiff enough for the
  // layer), not of the scene: frames another code wrote are not held to it.
  bool engine_only = false;
};
std::vector<ScenePrecondition> check_chute_scene(const DemParams& p);

// The depth (d_s) of the flowing layer settled at solid fraction 0.6 over the floor: its volume
// over 0.6 L W.
double settled_depth(const DemParams& p);

// The static overlap, relative to d_s, of a small particle at the bottom of the settled layer
// if it carried the whole column above it on one contact: (depth / d_s) m_s g / k_n with depth
// the flowing volume spread at solid fraction 0.6 over the floor. An upper bound of the real
// static overlaps (the load spreads over several contacts); flow adds collisions on top.
double weight_overlap_bound(const DemParams& p);
// The largest weight_overlap_bound check_chute_scene admits: where the overlap watch starts.
inline constexpr double max_weight_overlap = 0.2;

Scene make_chute_scene(const DemParams& p, Rng& rng);

}  // namespace sift::dem
