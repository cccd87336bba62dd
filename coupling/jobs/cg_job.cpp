// `sift cg RUN.h5 [--set cg.key=value]...`: coarse-grain the frames stored in a run file again,
// with the run's case and other [cg] settings, into a new run file with /cg and /fit. The frames
// go through the same accumulator as in the run, so the same samples give the same numbers.
#include <fmt/core.h>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/io/cg_output.hpp"
#include "sift/coupling/io/frames_writer.hpp"
#include "sift/coupling/io/run_file.hpp"
#include "sift/coupling/jobs.hpp"
#include "sift/coupling/pipeline/analysis.hpp"
#include "sift/coupling/pipeline/run_output.hpp"
#include "sift/error.hpp"
#include "sift/progress.hpp"

namespace sift::coupling {

int run_cg_job(const std::string& run_file, const std::vector<std::string>& sets,
               const JobOptions& o) {
  for (const auto& s : sets)
    if (s.rfind("cg.", 0) != 0)
      throw ConfigError("--set", 0, s.substr(0, s.find('=')), "",
                        "sift cg changes only the coarse-graining", "cg.* keys");
  h5::File in(run_file, h5::File::Mode::read_only);
  const h5::Group src = in.root();
  if (!src.has_attr("case_toml"))
    throw IoError(run_file, "/", "not a sift run file (no case_toml attribute)");
  const Case c = read_case_text(src.attr_string("case_toml"), run_file, sets);
  const auto names = frame_names(src);
  if (names.empty())
    throw IoError(run_file, "/dem/frames", "no stored frames (run with output.frames_interval > 0)");

  cg::CgAccumulator acc(c.cg);
  Progress progress(Progress::detect_style(o.quiet));
  progress.begin("cg", 0, static_cast<double>(names.size()), " frames");
  long used = 0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (!src.exists("dem/frames/" + names[k] + "/contacts"))
      throw IoError(run_file, "/dem/frames/" + names[k] + "/contacts",
                    "frame has no contacts (run with output.contacts = true)");
    const Frame f = read_frame(src, names[k], c.units.length(), c.units.time(), c.units.mass());
    if (acc.wants(f.t)) {
      acc.add(f);
      ++used;
    }
    progress.update(static_cast<double>(k + 1));
  }
  progress.finish();

  RunFile out(o.output, o.force);
  out.write_header(c);
  out.root().set_attr("source_run", run_file);
  const auto& windows = acc.results();
  write_cg_group(out.root(), c.cg, c.units, windows);
  const Analysis a = analyse(c, windows, std::cos(c.dem.angle_deg * M_PI / 180.0));
  write_fit_group(out.root(), c, a);
  out.commit();
  fmt::print(o.out, "cg: {} of {} stored frames sampled into {} windows; wrote {}\n", used,
             names.size(), windows.size(), out.path());
  return 0;
}

}  // namespace sift::coupling
