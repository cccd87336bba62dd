// What a cache line costs between the two cores of this machine, to read beside a two-thread
// DEM figure: on the 2-vCPU guests here the vCPUs are near each other in some hours and far
// apart in others (presumably the hypervisor's placement), and the engine's two-thread rate
// follows (docs/performance.md, "Two host states"). Two threads, spinning, hand a block of
// lines over:
//   round_trip: a flag set by thread 0, seen by thread 1, answered on a flag of its own and
//               seen by thread 0: the latency there and back (median of five batches);
//   own:        thread 0 writes one double of each line of a block of its own (a baseline);
//   shared:     the same, on lines thread 1 has just read (each write must invalidate thread
//               1's copy: the kick writing what the other thread's force loop read);
//   moved:      the same, on lines thread 1 has just written (a read of the other's dirty line).
//
//   core_to_core [--quick]
//
// Prints `core_to_core round_trip_ns=... own_ns=... shared_ns=... moved_ns=...` (ns per line).
#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

#include "bench_cli.hpp"

namespace {

struct alignas(128) Flag {
  std::atomic<int> v{0};
};

enum class Other { idle, reads, writes };

// ns per line for thread 0's pass over `lines` lines, `rounds` times, with thread 1 doing
// `other` to the same lines between two passes.
double pass_ns(int lines, int rounds, Other other) {
  std::vector<double> buf(8 * lines + 16);
  double* b = reinterpret_cast<double*>((reinterpret_cast<std::uintptr_t>(buf.data()) + 63) &
                                        ~std::uintptr_t(63));
  Flag go, done;
  volatile double sink = 0.0;  // keeps thread 1's reads
  std::thread helper([&] {
    double sum = 0.0;
    for (int r = 1; r <= rounds; ++r) {
      while (go.v.load(std::memory_order_acquire) != r) {
      }
      if (other == Other::reads)
        for (int i = 0; i < lines; ++i) sum += b[8 * i + 3];
      if (other == Other::writes)
        for (int i = 0; i < lines; ++i) b[8 * i + 3] += 1.0;
      done.v.store(r, std::memory_order_release);
    }
    sink = sum;
  });
  double busy = 0.0;
  for (int r = 1; r <= rounds; ++r) {
    go.v.store(r, std::memory_order_release);
    while (done.v.load(std::memory_order_acquire) != r) {
    }
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < lines; ++i) b[8 * i + 1] = 0.5 * b[8 * i + 1] + b[8 * i];
    busy += std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  }
  helper.join();
  return busy / rounds / lines;
}

double round_trip_ns(int rounds) {
  Flag ping, pong;  // each written by one thread only, read by the other
  std::thread helper([&] {
    for (int r = 1; r <= rounds; ++r) {
      while (ping.v.load(std::memory_order_acquire) != r) {
      }
      pong.v.store(r, std::memory_order_release);
    }
  });
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 1; r <= rounds; ++r) {
    ping.v.store(r, std::memory_order_release);
    while (pong.v.load(std::memory_order_acquire) != r) {
    }
  }
  const double ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  helper.join();
  return ns / rounds;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = sift::bench::quick_flag(argc, argv, "core_to_core");
  const int rounds = quick ? 2000 : 20000, lines = 1000;  // 64 kB: the boundary layer's size
  std::vector<double> trips;
  for (int k = 0; k < 5; ++k) trips.push_back(round_trip_ns(rounds * 2));
  std::sort(trips.begin(), trips.end());
  const double rt = trips[2];  // the median of five: a batch may lose its core for a while
  const double own = pass_ns(lines, rounds, Other::idle);
  const double shared = pass_ns(lines, rounds, Other::reads);
  const double moved = pass_ns(lines, rounds, Other::writes);
  fmt::print("core_to_core round_trip_ns={:.0f} own_ns={:.2f} shared_ns={:.2f} moved_ns={:.2f} "
             "lines={} load={}\n",
             rt, own, shared, moved, lines, sift::bench::load_average());
}
