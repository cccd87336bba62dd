#include "sift/coupling/workflows/coarse_grain.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/interop/frame_source.hpp"
#include "sift/coupling/io/output_lock.hpp"
#include "sift/coupling/io/cg_output.hpp"
#include "sift/coupling/io/frames_writer.hpp"
#include "sift/coupling/io/run_file.hpp"
#include "sift/coupling/pipeline/analysis.hpp"
#include "sift/coupling/pipeline/run_output.hpp"
#include "sift/error.hpp"
#include "sift/dem/gravity.hpp"
#include "sift/progress.hpp"

namespace sift::coupling {

namespace {

// The end of the last window: frames after it are read (and checked) but not sampled.
double last_window_end(const cg::CgParams& p) {
  double t = p.steady_t1 > p.steady_t0 ? p.steady_t1 : 0.0;
  for (const auto& w : cg::make_windows(p)) t = std::max(t, w.t1);
  return t;
}

// Finalises the windows, writes /cg, fits them and writes /fit: the same for both sources.
void write_cg_and_fit(RunFile& out, const Case& c, cg::CgAccumulator& acc) {
  const auto& windows = acc.results();
  write_cg_group(out.root(), c.cg, c.units, windows);
  const Analysis a = analyse(c, windows, dem::gravity_normal(c.dem.angle_deg));
  write_fit_group(out.root(), c, a);
}

// Every window must have received samples: an empty one would silently be missing from /cg and
// /fit (a steady window between two stored frames, frames that stop before the windows do).
void check_windows_sampled(cg::CgAccumulator& acc, const Case& c, const std::string& source) {
  int transient = 0;
  for (const auto& r : acc.results()) {
    if (!r.window.steady) ++transient;
    if (r.samples > 0) continue;
    const double t0 = c.units.to_user(r.window.t0, Dim::time),
                 t1 = c.units.to_user(r.window.t1, Dim::time);
    throw ConfigError(source, 0, r.window.steady ? "cg.steady_window" : "cg.windows", "",
                      r.window.steady
                          ? fmt::format("the steady window [{:.6g}, {:.6g}] has no sample", t0, t1)
                          : fmt::format("transient window {} [{:.6g}, {:.6g}] has no sample",
                                        transient, t0, t1),
                      "windows that the input's frames reach, each holding at least one frame");
  }
}

// A stored frame as `sift run` writes it: finite particles, contacts naming particles of the
// frame, times increasing. Anything else is refused, naming the frame and the particle.
void check_stored_frame(const cg::Frame& f, const std::string& run_file, const std::string& name,
                        double previous_t, std::size_t first_size) {
  const std::string where = "/dem/frames/" + name;
  if (!(f.length_x > 0.0) || !(f.length_y > 0.0) || !std::isfinite(f.area) || !(f.area > 0.0))
    throw IoError(run_file, where,
                  fmt::format("box {} x {}: not a periodic box", f.length_x, f.length_y));
  // sift's chute keeps its particles: index k is one particle in every frame.
  if (f.size() == 0 || (first_size > 0 && f.size() != first_size))
    throw IoError(run_file, where,
                  fmt::format("{} particles, {}", f.size(),
                              first_size > 0 ? fmt::format("the first frame has {}", first_size)
                                             : std::string("a frame without particles")));
  if (!std::isfinite(f.t) || !(f.t > previous_t))
    throw IoError(run_file, where,
                  fmt::format("time {} is not after the previous frame's {}", f.t, previous_t));
  for (std::size_t k = 0; k < f.size(); ++k)
    if (!f.position[k].allFinite() || !f.velocity[k].allFinite() || !std::isfinite(f.radius[k]) ||
        !std::isfinite(f.mass[k]) || !(f.radius[k] > 0.0) || !(f.mass[k] >= 0.0) ||
        (f.species[k] != base && !(f.mass[k] > 0.0)) ||  // a massless flowing particle: rho = 0
        f.species[k] < small || f.species[k] > base)
      throw IoError(run_file, where,
                    fmt::format("particle {}: position ({}, {}, {}), velocity ({}, {}, {}), "
                                "radius {}, mass {}, species {}: not a finite particle",
                                k, f.position[k].x(), f.position[k].y(), f.position[k].z(),
                                f.velocity[k].x(), f.velocity[k].y(), f.velocity[k].z(),
                                f.radius[k], f.mass[k], f.species[k]));
  const auto n = static_cast<long>(f.size());
  for (std::size_t k = 0; k < f.contacts.size(); ++k) {
    const cg::Contact& ct = f.contacts[k];
    if (ct.i < 0 || ct.i >= n || (ct.j >= n || (ct.j < 0 && ct.j != cg::Contact::floor_wall)) ||
        !ct.force.allFinite() || !ct.point.allFinite())
      throw IoError(run_file, where + "/contacts",
                    fmt::format("contact {} (particles {} and {} of {}) is not a contact of this "
                                "frame's particles",
                                k, ct.i, ct.j, n));
  }
}

// sift cg can sample only the frames the run stored, every output.frames_interval: the sampling
// interval is a multiple of it. One given with --set that is not is refused; the run's own (it
// sampled on the fly, usually far finer) becomes every frame's, and the output's case says so
// (it recorded 0.05 and sampled every 0.1).
void sample_stored_frames(Case& c, const std::vector<std::string>& sets, const std::string& run_file,
                          bool quiet) {
  const double every = c.output.frames_interval;
  if (!(every > 0.0)) return;  // no frames: refused below
  const double ratio = c.cg.sample_interval / every;
  const double whole = std::max(1.0, std::round(ratio));
  if (std::abs(ratio - whole) <= 1e-9 * whole) return;
  const auto user = [&](double t) { return c.units.to_user(t, Dim::time); };
  for (const auto& s : sets)
    if (s.rfind("cg.sample_interval=", 0) == 0)
      throw ConfigError("--set", 0, "cg.sample_interval", fmt::format("{:g}", user(c.cg.sample_interval)),
                        fmt::format("{} stored a frame every {:g}: sift cg samples only those",
                                    run_file, user(every)),
                        fmt::format("a multiple of {:g}", user(every)));
  const double effective = every * std::max(1.0, std::ceil(ratio - 1e-9));
  if (!quiet)
    fmt::print(stderr, "sift cg: {} sampled every {:g} on the fly and stored a frame every {:g}: "
                       "sampling every {:g} (cg.sample_interval in the output's case)\n",
               run_file, user(c.cg.sample_interval), user(every), user(effective));
  c.cg.sample_interval = effective;
}

}  // namespace

CgResult coarse_grain_stored(const std::string& run_file, const std::vector<std::string>& sets,
                          const OutputOptions& o) {
  for (const auto& s : sets)
    if (s.rfind("cg.", 0) != 0)
      throw ConfigError("--set", 0, s.substr(0, s.find('=')), "",
                        "sift cg changes only the coarse-graining", "cg.* keys");
  check_output_not_input(o.output, {run_file});
  OutputLock lock = claim_output(o.output, o.force);  // before the work, not after it
  if (run_file.ends_with(".partial"))
    throw ConfigError(run_file, 0, "", "", "a run file still being written, or left by an "
                      "interrupted run (.partial)",
                      "a complete run file: finish it with `sift run CASE -o NAME.h5 --resume`");
  h5::File in(run_file, h5::File::Mode::read_only);
  const h5::Group src = in.root();
  if (!src.has_attr("case_toml"))
    throw IoError(run_file, "/", "not a sift run file (no case_toml attribute)");
  Case c = read_stored_case_text(upgraded_case_text(src.attr_string("case_toml")), run_file, sets);
  sample_stored_frames(c, sets, run_file, o.quiet);
  const auto names = frame_names(src);
  if (names.empty())
    throw IoError(run_file, "/dem/frames", "no stored frames (run with output.frames_interval > 0)");

  cg::CgAccumulator acc(c.cg);
  Progress progress(Progress::detect_style(o.quiet));
  progress.begin("cg", 0, static_cast<double>(names.size()), " frames");
  long used = 0;
  double previous_t = -std::numeric_limits<double>::infinity();
  std::size_t first_size = 0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    // Frames are named 000000, 000001, ... (frames_writer); another group is not skipped.
    if (names[k].size() != 6 ||
        !std::all_of(names[k].begin(), names[k].end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
      throw IoError(run_file, "/dem/frames/" + names[k],
                    "unexpected group among the frames (named 000000, 000001, ...)");
    if (!src.exists("dem/frames/" + names[k] + "/contacts"))
      throw IoError(run_file, "/dem/frames/" + names[k] + "/contacts",
                    "frame has no contacts (run with output.contacts = true)");
    const cg::Frame f = read_frame(src, names[k], c.units.length(), c.units.time(), c.units.mass());
    check_stored_frame(f, run_file, names[k], previous_t, first_size);
    if (k == 0) first_size = f.size();
    previous_t = f.t;
    if (acc.wants(f.t)) {
      acc.add(f);
      ++used;
    }
    progress.update(static_cast<double>(k + 1));
  }
  progress.finish();
  check_windows_sampled(acc, c, run_file);

  RunFile out(o.output, o.force, false, std::move(lock));
  out.write_header(c);
  out.root().set_attr("source_run", run_file);
  write_cg_and_fit(out, c, acc);
  out.commit();
  return CgResult{out.path(), "stored", static_cast<long>(names.size()), used, acc.results().size()};
}

CgResult coarse_grain_foreign(const ForeignRun& run, const OutputOptions& o) {
  using namespace interop;
  {
    std::vector<std::string> inputs = run.inputs;
    inputs.insert(inputs.end(), run.contacts.begin(), run.contacts.end());
    inputs.push_back(run.config);
    for (const std::string& name : run.inputs)  // MercuryDPM: NAME.data and NAME.fstat
      for (const char* ext : {".data", ".fstat"}) inputs.push_back(name + ext);
    check_output_not_input(o.output, inputs);
  }
  OutputLock lock = claim_output(o.output, o.force);  // before the work, not after it
  const Format format = parse_format(run.format);
  const InteropSetup setup = read_interop_setup(run.config, run.sets);
  const Case& c = setup.c;
  if (setup.io.species.empty())
    throw ConfigError(setup.io.source, 0, "interop.species", "", "no species map",
                      "[interop] species = { \"1\" = \"small\", \"2\" = \"large\", \"3\" = \"base\" }");
  std::unique_ptr<FrameSource> source;
  if (format == Format::mercurydpm) {
    if (run.inputs.size() != 1 || !run.contacts.empty())
      throw ConfigError("sift cg", 0, "--from mercurydpm", "", "takes one NAME (NAME.data, NAME.fstat)",
                        "sift cg --from mercurydpm NAME");
    source = open_mercurydpm(run.inputs.front());
  } else {
    source = open_lammps(format, run.inputs, run.contacts, setup.io);
  }
  const Eigen::Vector3d g_dir = dem::gravity_direction(c.dem.angle_deg);

  cg::CgAccumulator acc(c.cg);
  Progress progress(Progress::detect_style(o.quiet));
  progress.begin("cg", 0, last_window_end(c.cg));
  long frames = 0, used = 0;
  RawFrame raw;
  std::vector<long> first_ids, ids;
  while (source->next(raw)) {
    // Converted (and so checked) even when not sampled: a bad frame is reported wherever it is.
    const cg::Frame f = to_frame(raw, setup.io, g_dir);
    // A periodic chute keeps its particles: index k (id order) is one particle in every frame.
    // A frame with others is a truncated or mixed-up dump (one empty frame moved rho by 0.46).
    ids.clear();
    for (const RawParticle& p : raw.particles) ids.push_back(p.id);
    std::sort(ids.begin(), ids.end());
    if (frames == 0) {
      first_ids = ids;
    } else if (ids != first_ids) {
      throw ConfigError(raw.particle_file, static_cast<int>(raw.particle_header_line), "", "",
                        fmt::format("frame at t = {} holds {} particles, not the {} of the first "
                                    "frame (ids added, dropped or replaced)",
                                    raw.t, ids.size(), first_ids.size()),
                        "the same particle ids in every frame");
    }
    ++frames;
    if (acc.wants(f.t)) {
      acc.add(f);
      ++used;
    }
    progress.update(f.t);
  }
  progress.finish();
  if (frames == 0)
    throw IoError(run.inputs.empty() ? std::string("sift cg") : run.inputs.front(), "",
                  "no frames in the input");
  check_windows_sampled(acc, c, run.inputs.front());

  RunFile out(o.output, o.force, false, std::move(lock));
  out.write_header(c);
  out.root().set_attr("source_format", format_name(format));
  std::string files;
  for (const auto& v : {run.inputs, run.contacts})
    for (const auto& s : v) files += (files.empty() ? "" : " ") + s;
  out.root().set_attr("source_run", files);
  write_cg_and_fit(out, c, acc);
  out.commit();
  return CgResult{out.path(), format_name(format), frames, used, acc.results().size()};
}

}  // namespace sift::coupling
