#pragma once
// The coarse-graining's view of sift's own DEM engine: one cg::Frame from the current state, with
// every contact (flowing, base and floor wall) listed once. The engine must record contacts
// (Engine::set_record_contacts(true)) for the step before.
#include "sift/cg/frame.hpp"
#include "sift/dem/engine.hpp"

namespace sift::coupling {

cg::Frame engine_frame(const dem::Engine& engine, bool with_contacts = true);

// The same into an existing cg::Frame, reusing its buffers: the DEM loop builds one cg::Frame per CG
// sample, and a warm cg::Frame then allocates nothing (the contact list alone is about 1.4 MB on the
// paper scene).
void engine_frame(const dem::Engine& engine, cg::Frame& out, bool with_contacts = true);

}  // namespace sift::coupling
