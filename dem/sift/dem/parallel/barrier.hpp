#pragma once
// A barrier for the threads of one parallel region, whose team must have exactly `threads`
// threads (Engine::advance_impl checks): it spins, then spins and yields, and only
// after yield_time sleeps (futex via C++20 atomic wait).
//
// Why not sleep early: on a virtual machine a thread that sleeps lets its vCPU halt, and waking
// a halted vCPU goes through the hypervisor, which may have handed the core to another guest
// meanwhile (the time shows as "steal"). The late thread of one barrier is then late at the
// next one too. On a 2-vCPU Zen 3 guest a barrier that slept after 2000 PAUSEs made two threads
// slower than one on the soft paper scene (5.5e6 against 7.2e6 particle-steps/s); one that
// keeps its vCPU busy gives 1.1e7 (docs/performance.md, 2026-12-17).
// Why yield: a waiter that only spins holds its core. Where another process's threads want the
// cores too (two 2-thread runs on 2 cores), the late thread may be waiting for exactly that
// core: pure spinning cut such a pair of runs to 1.2-1.5e6 each. Yielding hands the core over
// when someone else is runnable and costs a system call when no one is: 5.0-5.6e6 each for the
// pair, 12% below sleeping.
#include <atomic>
#include <chrono>
#include <thread>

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
    auto released = [&] { return generation_.load(std::memory_order_acquire) != gen; };
    for (int spin = 0; spin < spin_pauses; ++spin) {
      if (released()) return;
      SIFT_DEM_PAUSE();
    }
    const auto until = std::chrono::steady_clock::now() + yield_time;
    do {
      for (int spin = 0; spin < pauses_per_yield; ++spin) {
        if (released()) return;
        SIFT_DEM_PAUSE();
      }
      std::this_thread::yield();
    } while (std::chrono::steady_clock::now() < until);
    while (!released()) generation_.wait(gen, std::memory_order_acquire);
  }

 private:
  // Some tens of microseconds on x86, where most waits end; elsewhere PAUSE is a no-op and the
  // waiter goes almost at once to the yields.
  static constexpr int spin_pauses = 2000;
  static constexpr int pauses_per_yield = 256;   // 64 and 1024 measured alike
  // Longer than the waits a busy vCPU sees (2 ms was too short on the Zen 3 guest: 0.8-1.0e7);
  // a wait this long means the other thread is not coming soon, and the late wake-up of a
  // sleeper is small beside it.
  static constexpr std::chrono::milliseconds yield_time{10};
  const int threads_;
  std::atomic<int> count_{0};
  std::atomic<unsigned> generation_{0};
};

}  // namespace sift::dem
