// A run file names the commit its binary was built from (DESIGN §8's git_commit, the same value
// `sift --version` prints). The commit is stamped at build time, so a build after new commits
// records the new one; a stamp from configure time recorded the old one (a 100-s paper run of
// 2026-12-18 said b51dff1 and was built from 2a65b92).
#include <catch2/catch.hpp>

#include <string>

#include "cli/support/run_sift.hpp"

TEST_CASE("sift --version names the commit of the source tree it was built from", "[cli]") {
  const SiftResult head =
      run_command("git -C " + std::string(SIFT_SOURCE_DIR) + " rev-parse --short=12 HEAD 2>/dev/null");
  if (head.status != 0 || head.output.size() < 12) {
    WARN("the source tree is not a git checkout: nothing to compare");
    return;
  }
  const std::string commit = head.output.substr(0, 12);
  const SiftResult v = run_sift("--version");
  INFO(v.output);
  CHECK(v.status == 0);
  CHECK(has(v.output, "(" + commit));
}
