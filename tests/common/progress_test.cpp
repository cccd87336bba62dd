// The progress line: durations rounded before they are split into units, and the two kinds of
// progress (simulated time, a count of things) each read the way they should.
#include <catch2/catch.hpp>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "sift/progress.hpp"

TEST_CASE("progress: durations round to whole units before splitting", "[progress]") {
  CHECK(sift::format_seconds(45.2) == "45s");
  CHECK(sift::format_seconds(59.6) == "1m00s");
  CHECK(sift::format_seconds(779.6) == "13m00s");  // not 12m60s
  CHECK(sift::format_seconds(3599.6) == "1h00m");
  CHECK(sift::format_seconds(7530.0) == "2h06m");  // 2 h 5.5 min
  CHECK(sift::format_seconds(-1.0) == "?");
}

TEST_CASE("progress: counted phases print n/N with their unit, time phases t = ", "[progress]") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f);
  {
    sift::Progress p(sift::Progress::Style::plain, f, 0.0);
    p.begin("sweep", 0, 15, " runs");
    p.update(3);
    p.finish();
    p.begin("dem", 0, 600);
    p.update(150);
    p.finish();
    // A count whose end is only a bound (a fit's solves) ends where it got to.
    p.begin("pde fit", 0, 805, " PDE solves");
    p.update(81);
    p.finish_at_last();
  }
  std::rewind(f);
  std::string text(4096, '\0');
  text.resize(std::fread(text.data(), 1, text.size(), f));
  std::fclose(f);
  INFO(text);
  CHECK(text.find("sweep: 3/15 runs (20.0%)") != std::string::npos);
  CHECK(text.find("sweep: done, 15 runs in") != std::string::npos);
  CHECK(text.find("dem: t = 150/600 (25.0%)") != std::string::npos);
  CHECK(text.find("ETA") != std::string::npos);
  CHECK(text.find("pde fit: done, 81 PDE solves in") != std::string::npos);
}

// A phase that ends early (an exception unwinding, a signal) must not read "done" (issue: a run
// stopped at t = 37 printed "dem: done, t = 60").
TEST_CASE("progress: a phase that fails or is stopped says so, in the case's time unit", "[progress]") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f);
  try {
    sift::Progress p(sift::Progress::Style::plain, f, 1e9);
    p.begin("dem", 0, 100, "", " s");
    p.update(37);
    throw std::runtime_error("blow-up");
  } catch (const std::runtime_error&) {
  }
  {
    sift::Progress p(sift::Progress::Style::plain, f, 1e9);
    p.begin("dem", 0, 60, "", " s");
    p.update(12.5);
    p.stop("interrupted");
    p.begin("settle", 0, 2, "", " s");
    p.finish();
  }
  std::rewind(f);
  std::string text(4096, '\0');
  text.resize(std::fread(text.data(), 1, text.size(), f));
  std::fclose(f);
  INFO(text);
  CHECK(text.find("dem: failed at t = 37 s of 100 s") != std::string::npos);
  CHECK(text.find("dem: interrupted at t = 12.5 s of 60 s") != std::string::npos);
  CHECK(text.find("settle: done, t = 2 s in") != std::string::npos);
  CHECK(text.find("dem: done") == std::string::npos);
}
