#pragma once
// The real workload of a `sift run`, for the DEM benchmarks' --from option (bench/dem_throughput,
// bench/dem_vs_lammps): the state of a run's checkpoint with its own case's parameters.
#include <fmt/core.h>

#include <string>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/io/checkpoint.hpp"

namespace sift::bench {

struct CheckpointWorkload {
  coupling::Case c;
  dem::State state;
  std::string description;  // "the state of `PATH` at t = ... (t_c = ..., dt = ..., skin ...)"
};

inline CheckpointWorkload read_checkpoint_workload(const std::string& path) {
  CheckpointWorkload w;
  std::string case_toml;
  w.state = coupling::read_checkpoint(path, &case_toml);
  // The stored [limits] are bounds on the work of the run that wrote it, as sift run's resume
  // treats them: an older checkpoint's lower default must not refuse its own workload.
  w.c = coupling::read_case_text(
      coupling::without_case_lines(case_toml,
                                   [](std::string_view table, std::string_view) {
                                     return table == "limits";
                                   }),
      path);
  const auto& u = w.c.units;
  const std::string tu = u.si ? " s" : "";
  auto time = [&](double t) { return u.to_user(t, coupling::Dim::time); };
  w.description = fmt::format(
      "the state of `{}` at t = {:.4g}{} (its case's parameters: t_c = {:.4g}{}, dt = {:.4g}{}, "
      "skin {}{} d_s)",
      path, time(static_cast<double>(w.state.step) * w.c.dem.time_step), tu,
      time(w.c.dem.contact_time), tu, time(w.c.dem.time_step), tu,
      w.c.dem.adaptive_skin ? "adaptive up to " : "", w.c.dem.skin);
  return w;
}

}  // namespace sift::bench
