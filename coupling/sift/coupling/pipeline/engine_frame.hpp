#pragma once
// The coarse-graining's view of sift's own DEM engine: one Frame from the current state, with
// every contact (flowing, base and floor wall) listed once. The engine must record contacts
// (Engine::set_record_contacts(true)) for the step before.
#include "sift/coupling/cg/frame.hpp"
#include "sift/dem/engine.hpp"

namespace sift::coupling {

Frame engine_frame(const dem::Engine& engine, bool with_contacts = true);

}  // namespace sift::coupling
