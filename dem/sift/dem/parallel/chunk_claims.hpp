#pragma once
// Chunks [0, n) of a loop shared by the threads of one parallel region, dealt out while it
// runs: each thread starts at the front of its own block of chunks (contiguous, so it reads
// the particles near those it has just read) and, once its block is done, takes chunks from
// the back of the others' blocks. For work whose cost per chunk differs between the threads
// from step to step (one core slower than the other, the other core's cache lines), where a
// split fixed in advance waits for the slower thread. Which thread runs a chunk then depends on
// timing, so a loop may use it only where a chunk's result does not depend on who ran it (the
// partner search: each chunk writes its own rows).
#include <atomic>
#include <cstdint>
#include <memory>

#include "sift/dem/parallel/thread_private.hpp"

namespace sift::dem {

class ChunkClaims {
 public:
  // Before the loop, on one thread, with a barrier between this and the first claim.
  void reset(int chunks, int threads) {
    if (threads != threads_) {
      blocks_ = std::make_unique<Block[]>(threads);
      threads_ = threads;
    }
    auto bound = [&](int t) {
      return static_cast<std::uint64_t>(static_cast<long long>(chunks) * t / threads);
    };
    for (int t = 0; t < threads; ++t)
      blocks_[t].span.store(bound(t) | bound(t + 1) << 32, std::memory_order_relaxed);
  }
  // The next chunk for thread `thread`, or -1 once every chunk is taken.
  int claim(int thread) {
    int c = take(blocks_[thread], true);
    for (int k = 1; c < 0 && k < threads_; ++k) c = take(blocks_[(thread + k) % threads_], false);
    return c;
  }

 private:
  // Chunks [lo, hi) of a block not yet taken, as lo | hi << 32 in one word: the owner takes lo,
  // the others hi - 1, each by one compare-and-swap, so no chunk is taken twice.
  struct alignas(thread_private_alignment) Block {
    std::atomic<std::uint64_t> span{0};
  };
  static int take(Block& b, bool front) {
    std::uint64_t s = b.span.load(std::memory_order_relaxed);
    for (;;) {
      const std::uint64_t lo = s & 0xffffffffu, hi = s >> 32;
      if (lo >= hi) return -1;
      const std::uint64_t next = front ? (lo + 1) | hi << 32 : lo | (hi - 1) << 32;
      if (b.span.compare_exchange_weak(s, next, std::memory_order_relaxed))
        return static_cast<int>(front ? lo : hi - 1);
    }
  }
  std::unique_ptr<Block[]> blocks_;
  int threads_ = 0;
};

}  // namespace sift::dem
