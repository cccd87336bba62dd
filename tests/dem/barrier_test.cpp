// The step barrier's contract (dem/sift/dem/parallel/barrier.hpp): no thread leaves a round
// before every thread has arrived, every write made before the barrier is seen after it, and a
// barrier object serves round after round. Checked for each of its three ways of waiting: the
// short spin, the spin with yields, and the sleep after yield_time (a thread that arrives 30 ms
// late).
#include <catch2/catch.hpp>

#include <omp.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "sift/dem/parallel/barrier.hpp"

using sift::dem::Barrier;

namespace {

// Each round, every thread writes its slot and then, after the barrier, reads everyone's: all
// must hold this round's value. A second barrier keeps the next round's writes from racing
// ahead of the reads. Returns the number of stale reads seen.
int stale_reads(int threads, int rounds, int late_thread, std::chrono::milliseconds lateness,
                int late_every) {
  Barrier barrier(threads);
  std::vector<std::atomic<int>> slot(threads);
  for (auto& s : slot) s.store(-1);
  std::atomic<int> stale{0};
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    for (int r = 0; r < rounds; ++r) {
      if (t == late_thread && r % late_every == 0) std::this_thread::sleep_for(lateness);
      slot[t].store(r, std::memory_order_relaxed);  // ordered only by the barrier
      barrier.arrive_and_wait();
      for (int u = 0; u < threads; ++u)
        if (slot[u].load(std::memory_order_relaxed) != r) stale.fetch_add(1);
      barrier.arrive_and_wait();
    }
  }
  return stale.load();
}

}  // namespace

TEST_CASE("Barrier: every thread sees every write of the round, round after round", "[dem]") {
  // No lateness: the waits end in the spin or the yields.
  CHECK(stale_reads(2, 20000, -1, std::chrono::milliseconds(0), 1) == 0);
  CHECK(stale_reads(3, 5000, -1, std::chrono::milliseconds(0), 1) == 0);
  // One thread a few ms late every 50th round: the others wait through the yields.
  CHECK(stale_reads(2, 500, 1, std::chrono::milliseconds(3), 50) == 0);
}

TEST_CASE("Barrier: a thread later than the yield time wakes the sleepers", "[dem]") {
  // 30 ms is beyond yield_time (10 ms): the others sleep on the futex and must be woken.
  const auto t0 = std::chrono::steady_clock::now();
  CHECK(stale_reads(2, 10, 0, std::chrono::milliseconds(30), 1) == 0);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(s >= 0.3);  // every round waited for the late thread
}
