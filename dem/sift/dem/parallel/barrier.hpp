#pragma once
// A barrier for the threads of one parallel region that spins briefly, then sleeps (futex via
// C++20 atomic wait). OpenMP's own barrier in libgomp spins for long when it believes every
// thread has a core; on a shared machine, where another process holds one of the cores, that
// spinning burns the time slice the late thread needs and a step can cost milliseconds.
#include <atomic>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define SIFT_DEM_PAUSE() _mm_pause()
#else
#define SIFT_DEM_PAUSE() ((void)0)
#endif

namespace sift::dem {

class Barrier {
 public:
  explicit Barrier(int threads) : threads_(threads) {}

  // All writes before the call, by any thread, are visible to every thread after it.
  void arrive_and_wait() {
    if (threads_ <= 1) return;
    const unsigned gen = generation_.load(std::memory_order_acquire);
    if (count_.fetch_add(1, std::memory_order_acq_rel) == threads_ - 1) {
      count_.store(0, std::memory_order_relaxed);
      generation_.fetch_add(1, std::memory_order_acq_rel);
      generation_.notify_all();
      return;
    }
    for (int spin = 0; spin < spin_limit; ++spin) {
      if (generation_.load(std::memory_order_acquire) != gen) return;
      SIFT_DEM_PAUSE();
    }
    while (generation_.load(std::memory_order_acquire) == gen)
      generation_.wait(gen, std::memory_order_acquire);
  }

 private:
  static constexpr int spin_limit = 2000;  // some tens of microseconds
  const int threads_;
  std::atomic<int> count_{0};
  std::atomic<unsigned> generation_{0};
};

}  // namespace sift::dem
