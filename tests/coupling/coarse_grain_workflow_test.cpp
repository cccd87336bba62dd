// `sift cg --from mercurydpm` end to end against `sift cg RUN.h5`: the same frames, once stored as
// sift's own HDF5 frames and once written as MercuryDPM files, give the same /cg windows (every
// field, mean and standard error) through the two commands.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "cg/cg_test_frames.hpp"
#include "coupling/interop_test_files.hpp"
#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/workflows/coarse_grain.hpp"
#include "sift/coupling/io/frames_writer.hpp"
#include "sift/coupling/io/run_file.hpp"
#include "sift/h5/h5.hpp"

namespace fs = std::filesystem;
using namespace sift::coupling;
namespace cg = sift::cg;
using namespace sift::cg;

TEST_CASE("interop: sift cg --from mercurydpm gives the /cg of sift cg on the same frames in HDF5",
          "[interop]") {
  const fs::path dir =
      fs::temp_directory_path() / ("sift_interop_job_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string case_text =
      "[dem]\nangle = 25.0\nt_end = 1.0\n"
      "[cg]\nwidth = 0.8\ndz = 0.05\nsample_interval = 0.1\nsteady_window = [0.0, 1.0]\n"
      "windows = { start = 0.0, stop = 0.5, length = 0.5 }\nblocks = 2\n";
  const Case c = read_case_text(case_text, "job-test");
  const std::string run = (dir / "run.h5").string(), stem = (dir / "run").string();
  {
    RunFile rf(run, true);
    rf.write_header(c);
    for (int k = 0; k <= 10; ++k) {
      Frame f = cg::testing::random_frame(100 + k);
      f.t = 0.1 * k;
      write_frame(rf.root(), k, f, {}, true);
      interop::testing::append_mercurydpm(stem, f);
    }
    rf.commit();
  }
  const std::string config = (dir / "io.toml").string();
  std::ofstream(config)
      << case_text
      << "[interop]\nspecies = { \"0\" = \"small\", \"1\" = \"large\", \"2\" = \"base\" }\n";

  OutputOptions o;
  o.quiet = true;
  o.force = true;
  o.output = (dir / "a.h5").string();
  const CgResult a = coarse_grain_stored(run, {}, o);
  o.output = (dir / "b.h5").string();
  const CgResult b = coarse_grain_foreign(ForeignRun{"mercurydpm", {stem}, {}, config, {}}, o);
  CHECK(a.frames == 11);
  CHECK(b.frames == 11);
  CHECK(a.used == b.used);

  sift::h5::File fa((dir / "a.h5").string(), sift::h5::File::Mode::read_only);
  sift::h5::File fb((dir / "b.h5").string(), sift::h5::File::Mode::read_only);
  const auto ga = fa.root().open_group("cg"), gb = fb.root().open_group("cg");
  CHECK(ga.read_double("samples") == gb.read_double("samples"));
  CHECK(ga.read_double("samples").front() == 6);  // t = 0, 0.1, ..., 0.5
  int compared = 0;
  for (const auto& name : ga.children()) {
    const auto a = ga.read_double(name), b = gb.read_double(name);
    INFO(name);
    REQUIRE(a.size() == b.size());
    double scale = 0, diff = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (std::isnan(a[k]) && std::isnan(b[k])) continue;
      scale = std::max(scale, std::abs(a[k]));
      diff = std::max(diff, std::abs(a[k] - b[k]));
    }
    CHECK(diff <= 1e-12 * scale);
    ++compared;
  }
  CHECK(compared > 40);
  CHECK(fb.root().attr_string("source_format") == "mercurydpm");
  fs::remove_all(dir);
}
