// ChunkClaims (dem/sift/dem/parallel/chunk_claims.hpp): every chunk goes to exactly one
// claim, a thread starts at the front of its own block, and a thread whose block is done takes
// the others' chunks from the back. The partner search relies on the first property for its
// lists (each chunk's rows computed once) and on the others for its balance.
#include <catch2/catch.hpp>

#include <omp.h>

#include <atomic>
#include <vector>

#include "sift/dem/parallel/chunk_claims.hpp"

using sift::dem::ChunkClaims;

TEST_CASE("ChunkClaims: a lone claimant takes its own block in order, then the others' from "
          "the back", "[dem]") {
  ChunkClaims claims;
  // 10 chunks, 3 threads: blocks [0, 3), [3, 6), [6, 10) (10 t / 3).
  claims.reset(10, 3);
  std::vector<int> got;
  for (int c; (c = claims.claim(1)) >= 0;) got.push_back(c);
  CHECK(got == std::vector<int>{3, 4, 5, 9, 8, 7, 6, 2, 1, 0});
  CHECK(claims.claim(0) == -1);
  CHECK(claims.claim(2) == -1);
  // A reset deals the chunks again. Fewer chunks than threads leaves blocks empty: blocks
  // [0, 0), [0, 1), [1, 2).
  claims.reset(2, 3);
  CHECK(claims.claim(0) == 0);  // its own block is empty: block 1's last
  CHECK(claims.claim(2) == 1);  // its own
  CHECK(claims.claim(0) == -1);
  claims.reset(0, 2);
  CHECK(claims.claim(0) == -1);
  CHECK(claims.claim(1) == -1);
}

TEST_CASE("ChunkClaims: threads claiming at once take every chunk exactly once", "[dem]") {
  for (int threads : {2, 3, 4}) {
    for (int chunks : {1, 7, 64, 1000}) {
      ChunkClaims claims;
      std::vector<std::atomic<int>> taken(chunks);
      for (int round = 0; round < 50; ++round) {
        for (auto& k : taken) k.store(0);
        claims.reset(chunks, threads);
#pragma omp parallel num_threads(threads)
        {
          const int t = omp_get_thread_num();
          for (int c; (c = claims.claim(t)) >= 0;) taken[c].fetch_add(1);
        }
        int wrong = 0;
        for (auto& k : taken) wrong += k.load() != 1;
        INFO("threads " << threads << ", chunks " << chunks << ", round " << round);
        REQUIRE(wrong == 0);
      }
    }
  }
}
