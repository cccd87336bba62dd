#pragma once
// The periodic bidisperse chute (DESIGN §2): a rough base of fixed small particles placed by
// random sequential addition (RSA) on z = 0, and the flowing mixture placed as a loose random
// packing (RSA in 3D) above it, all deterministic from the seed.
#include "sift/dem/dem_params.hpp"
#include "sift/dem/rng.hpp"
#include "sift/dem/scene/scene.hpp"

namespace sift::dem {

// Area fraction at which random sequential addition of equal discs jams (Feder 1980; Hinrichsen,
// Feder & Jossang 1986): base_coverage is the base's area fraction relative to it.
inline constexpr double rsa_jamming_area_fraction = 0.5472;

Scene make_chute_scene(const DemParams& p, Rng& rng);

}  // namespace sift::dem
