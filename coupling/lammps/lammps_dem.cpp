#include "sift/coupling/lammps/lammps_dem.hpp"

#include <fcntl.h>
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/io/run_file.hpp"
#include "sift/coupling/interop/frame_source.hpp"
#include "sift/coupling/io/checkpoint.hpp"
#include "sift/coupling/lammps/lammps_deck.hpp"
#include "sift/coupling/lammps/lammps_process.hpp"
#include "sift/coupling/lammps/step_forces.hpp"
#include "sift/dem/failure/overlap_watch.hpp"
#include "sift/dem/rng.hpp"
#include "sift/dem/scene/chute_scene.hpp"
#include "sift/error.hpp"
#include "sift/progress.hpp"

namespace sift::coupling::lammps {

namespace fs = std::filesystem;

namespace {

// How sift's LAMMPS dumps are read: types 1, 2, 3 are small, large and base; the units are
// sift's scaled ones; the time is step x dt, bit for bit as sift's engine counts it.
interop::InteropConfig reader_config(const Case& c, const dem::Scene& scene) {
  interop::InteropConfig io;
  io.species = {{1, small}, {2, large}, {3, base}};
  io.density[-1] = 6.0 / std::numbers::pi;
  io.time_step = c.dem.time_step;
  io.length_x = scene.length;
  io.length_y = scene.width;
  io.source = "sift's LAMMPS deck";
  return io;
}

// The largest overlap of a frame relative to the smaller diameter (pairs and floor wall).
double frame_overlap(const cg::Frame& f) {
  double worst = 0.0;
  for (const cg::Contact& k : f.contacts) {
    const double ai = f.radius[k.i];
    double delta, dmin;
    if (k.j == cg::Contact::floor_wall) {
      delta = ai - f.position[k.i].z();
      dmin = 2.0 * ai;
    } else {
      const Eigen::Vector3d d = f.nearest_image(f.position[k.i] - f.position[k.j]);
      delta = ai + f.radius[k.j] - d.norm();
      dmin = 2.0 * std::min(ai, f.radius[k.j]);
    }
    worst = std::max(worst, delta / dmin);
  }
  return worst;
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) throw IoError(path.string(), "", "cannot write (disk full?)");
}

void sync_file(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError(path.string(), "", "LAMMPS wrote no restart file");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw h5::WriteError(path.string(), "", "cannot sync the restart file to disk");
}

struct Progressed {
  long long step = 0;
  std::string restart;  // file name inside the work folder ("" = start from the data file)
};

void save(const RunOptions& o, const Case& c, const Progressed& at, const cg::CgAccumulator& acc,
          const OverlapRecord& overlap) {
  write_checkpoint_file(o.checkpoint, format_case(c), [&](const h5::Group& root) {
    root.set_attr("run_id", o.run_id);
    const h5::Group g = root.require_group("lammps_state");
    g.set_attr("step", static_cast<std::int64_t>(at.step));
    g.set_attr("restart", at.restart);
    acc.save(root.require_group("cg_accumulator"));
    root.write("peak_overlap", overlap.peak);
  });
}

Progressed restore(const RunOptions& o, cg::CgAccumulator& acc, OverlapRecord& overlap) {
  Progressed at;
  read_checkpoint_file(o.checkpoint, nullptr, [&](const h5::Group& root) {
    if (!root.exists("lammps_state"))
      throw IoError(o.checkpoint, "/lammps_state", "not a checkpoint of a LAMMPS run");
    const h5::Group g = root.open_group("lammps_state");
    at.step = g.attr_int64("step");
    at.restart = g.attr_string("restart");
    acc.restore(root.open_group("cg_accumulator"));
    overlap.peak = root.read_double("peak_overlap");
  });
  if (!at.restart.empty() && !fs::exists(fs::path(o.work_dir) / at.restart))
    throw IoError(o.checkpoint, "/lammps_state",
                  fmt::format("its LAMMPS restart file {} is gone",
                              (fs::path(o.work_dir) / at.restart).string()));
  return at;
}

}  // namespace

std::string work_dir_for(const std::string& run_file) {
  return beside_run_file(run_file, ".lammps");
}

std::string require_lmp() {
  if (auto lmp = find_lmp()) return *lmp;
  throw ConfigError("", 0, "dem.engine", "\"lammps\"",
                    "LAMMPS's lmp is not on PATH (nor named by $SIFT_LMP)",
                    "install Debian's lammps (scripts/install-deps --with-lammps), or dem.engine "
                    "= \"sift\"");
}

DemRecord run_dem(const Case& c, const RunOptions& o, cg::CgAccumulator& acc,
                  OverlapRecord& overlap) {
  const std::string lmp = require_lmp();
  if (o.ranks > 1) {
    const std::string launcher = lmp_command(lmp, o.ranks, "", "").front();
    if (!find_on_path(launcher))
      throw ConfigError("--ranks", 0, "--ranks", std::to_string(o.ranks),
                        fmt::format("the MPI launcher {} is not on PATH", launcher),
                        "Debian's openmpi-bin (scripts/install-deps), $SIFT_LAMMPS_LAUNCHER, or "
                        "--ranks 1");
  }
  const dem::DemParams& p = c.dem;
  dem::Rng rng(p.seed);
  const dem::Scene scene = dem::make_chute_scene(p, rng);  // as dem::Engine(params) builds it
  const fs::path dir = fs::absolute(o.work_dir);
  fs::create_directories(dir);

  const double dt = p.time_step;
  const auto total = static_cast<long long>(std::llround(p.t_end / dt));
  const auto every = std::max<long long>(1, std::llround(c.cg.sample_interval / dt));
  const auto seg = std::max(every, static_cast<long long>(std::llround(c.cg.windows.length / dt)));
  const interop::InteropConfig io = reader_config(c, scene);
  const Eigen::Vector3d gdir = scene.gravity.normalized();
  const double blow_up = dem::OverlapWatch{}.limit;

  Progressed at;
  if (o.resume) {
    at = restore(o, acc, overlap);
  } else {
    std::ofstream data(dir / "scene.data");
    write_data_file(data, scene, p);
    data.close();
    if (!data) throw IoError((dir / "scene.data").string(), "", "cannot write (disk full?)");
    save(o, c, at, acc, overlap);  // so that an interrupt in the first segment can be resumed
  }
  const std::string time_unit = c.units.si ? " s" : "";
  Progress progress(Progress::detect_style(o.quiet));
  progress.begin("lammps", c.units.to_user(at.step * dt, Dim::time),
                 c.units.to_user(p.t_end, Dim::time), "", time_unit);
  DemRecord rec;
  rec.engine = "lammps";
  rec.dt = dt;
  rec.gravity = scene.gravity;
  rec.workers = o.ranks;
  rec.first_step = at.step;
  for (int s : scene.species) (s == base ? rec.n_base : rec.n_flow)++;

  cg::Frame frame;
  try {
    while (at.step < total) {
      const long long next = std::min(total, (at.step / seg + 1) * seg);
      Segment s;
      s.from_restart = !at.restart.empty();
      s.start_file = s.from_restart ? at.restart : "scene.data";
      s.steps = next - at.step;
      s.dump_every = every;
      s.atoms_dump = "atoms.dump";
      s.pairs_dump = "pairs.dump";
      // Two restart files in turn: the one the checkpoint names is never the one being written.
      s.restart_out = at.restart == "state.a.restart" ? "state.b.restart" : "state.a.restart";
      write_file(dir / "segment.in", input_deck(p, scene, s));
      const std::string log = (dir / "log.lammps").string(), out = (dir / "lmp.out").string();
      // A message must never quote the previous segment's log.
      fs::remove(log);
      fs::remove(out);
      const int rc = run_process(lmp_command(lmp, o.ranks, "segment.in", log), dir.string(), out,
                                 o.stop);
      if (rec.engine_version.empty()) rec.engine_version = version_from_log(log);
      const double t_at = c.units.to_user(at.step * dt, Dim::time);
      if (o.stop && *o.stop) {
        progress.stop("interrupted");
        throw Interrupted(t_at, at.step, -1,
                          fmt::format("interrupted by signal {}; checkpoint {} is at t = {:.6g}{}, {}",
                                      o.stop->load(), o.checkpoint, t_at, time_unit,
                                      o.how_to_continue),
                          time_unit);
      }
      if (rc != 0) {
        if (const std::string why = launcher_refusal(out); !why.empty())
          throw SimulationError(at.step * dt, at.step, -1,
                                fmt::format("LAMMPS did not start: {} (its output: {})", why, out));
        throw SimulationError(at.step * dt, at.step, -1,
                              fmt::format("LAMMPS failed (exit status {}) in the segment from "
                                          "step {}: {}; its log: {}, its output: {}",
                                          rc, at.step,
                                          fs::exists(log) ? error_from_log(log)
                                                          : "no log (" + error_from_log(out) + ")",
                                          log, out));
      }
      // The segment's frames, each once (a frame at the segment's first step is the previous
      // segment's last one, but for the run's first: the starting state, sampled at t = 0 as
      // sift's engine does).
      // Our own deck wrote these dumps: a bad one is a failed run (exit 3), not bad input.
      try {
      const auto source = interop::open_lammps(interop::Format::lammps,
                                               {(dir / s.atoms_dump).string()},
                                               {(dir / s.pairs_dump).string()}, io);
      interop::RawFrame raw;
      while (source->next(raw)) {
        const auto step = static_cast<long long>(std::llround(raw.t / dt));
        const bool start = step == 0 && !s.from_restart;
        if (step <= at.step && !start) continue;
        // pair/local's forces are those after the closing kick; at the start no kick was made.
        if (!start) restore_step_forces(raw, p);
        frame = interop::to_frame(raw, io, gdir);
        frame.t = static_cast<double>(step) * dt;
        const double worst = frame_overlap(frame);
        double& peak = overlap.peak[overlap.bin(frame.t)];
        peak = std::max(peak, worst);
        if (!(worst <= blow_up))  // NaN too
          throw SimulationError(frame.t, step, -1,
                                fmt::format("overlap {:.3g}% of the smaller diameter in LAMMPS's "
                                            "frame: a blow-up, not a soft contact (is "
                                            "dem.time_step too large for dem.contact_time?)",
                                            100 * worst));
        if (acc.wants(frame.t)) acc.add(frame);
      }
      } catch (const ConfigError& e) {
        throw SimulationError(at.step * dt, at.step, -1,
                              std::string("LAMMPS's dumps cannot be read: ") + e.what());
      }
      fs::remove(dir / s.atoms_dump);
      fs::remove(dir / s.pairs_dump);
      sync_file(dir / s.restart_out);  // on disk before the checkpoint names it
      const std::string old = at.restart;
      at = Progressed{next, s.restart_out};
      save(o, c, at, acc, overlap);
      if (!old.empty()) fs::remove(dir / old);
      progress.update(c.units.to_user(at.step * dt, Dim::time));
    }
  } catch (const Interrupted&) {
    throw;
  } catch (const SimulationError& e) {
    progress.stop("failed");
    throw e.in_units(c.units.to_user(1.0, Dim::time), time_unit);
  }
  progress.finish();
  rec.steps = at.step;
  if (rec.engine_version.empty()) rec.engine_version = version_from_log((dir / "log.lammps").string());
  return rec;
}

}  // namespace sift::coupling::lammps
