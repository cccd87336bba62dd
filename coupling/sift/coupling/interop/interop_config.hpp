#pragma once
// How to read another code's run (MercuryDPM, LAMMPS, LIGGGHTS) into sift's Frames: the [interop]
// table of the file given to `sift cg --from FORMAT ... --config FILE`. The rest of that file is an
// ordinary case file ([cg] windows and kernel, dem.angle for g cos(theta), dem.size_ratio, and
// [dem.units] for SI output), read by the same case reader as `sift run`, with the same line
// numbers in its messages. docs/interop.md lists every key.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sift/coupling/case/case.hpp"
#include "sift/cg/frame.hpp"

namespace sift::coupling::interop {

enum class Format { mercurydpm, lammps, liggghts };
Format parse_format(const std::string& name);  // ConfigError naming --from on anything else
std::string format_name(Format f);

struct InteropConfig {
  // File species (MercuryDPM species index, LAMMPS atom type) -> Species. Every species met in
  // a file must be listed: an unlisted one is an error, never silently dropped.
  std::map<long, int> species;
  // Fixed-particle rule, on top of species mapped to "base": particles whose centre lies below
  // fixed_below (file length units) are base particles (a rough base glued in place).
  std::optional<double> fixed_below;
  // Periodic box lengths in x and y (file length units); unset = from each frame's header.
  std::optional<double> length_x, length_y;
  // File units -> sift's scaled units (d_s, sqrt(d_s/g), small-particle mass).
  double d_s = 1.0;                 // small-particle diameter
  double gravity = 1.0;             // |g|
  std::map<long, double> density;   // per file species; the key -1 holds the default for all
  std::optional<double> time_step;  // LAMMPS/LIGGGHTS: time = step * time_step when no ITEM: TIME
  std::string source;               // the config file, for messages

  double density_of(long file_species) const;
  // Scale factors from file units to scaled units (multiply file values by these).
  double length_scale() const { return 1.0 / d_s; }
  double time_scale() const;
  double mass_scale() const;  // 1 / (density of the small species * pi d_s^3 / 6)
  double force_scale() const {
    return length_scale() / (time_scale() * time_scale()) * mass_scale();
  }
};

struct InteropSetup {
  Case c;            // the case part: [cg], dem.angle, ..., [dem.units]
  InteropConfig io;  // the [interop] table
};

// Reads `path` (may be "" = defaults only) and applies --set overrides: interop.* keys go to the
// [interop] table, the others (cg.*, dem.*) to the case. Errors name the file and line, or --set.
InteropSetup read_interop_setup(const std::string& path, const std::vector<std::string>& sets);

}  // namespace sift::coupling::interop
