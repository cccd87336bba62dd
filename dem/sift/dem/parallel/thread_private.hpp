#pragma once
// Alignment for data that one thread writes while another thread writes its neighbour: a
// vector's header (begin, end, capacity) changes at every push_back, so two threads' vectors
// side by side in one cache line pass that line between their cores at every push ("false
// sharing"). 128 bytes, not 64: the L2's adjacent-line prefetcher fetches lines in pairs.
// Measured on the soft paper state, 2 threads (Zen 5): the partner search and the spring save
// took 73% and 37% more CPU time than on 1 thread before their per-thread parts were aligned.
#include <cstddef>

namespace sift::dem {

inline constexpr std::size_t thread_private_alignment = 128;

}  // namespace sift::dem
