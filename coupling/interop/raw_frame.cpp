#include "sift/coupling/interop/raw_frame.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include "sift/cg/contact_point.hpp"
#include "sift/error.hpp"

namespace sift::coupling::interop {

namespace {

[[noreturn]] void bad(const std::string& file, long line, const std::string& what,
                      const std::string& allowed) {
  throw ConfigError(file, static_cast<int>(line), "", "", what, allowed);
}

// Of the frame's indices (not the file's ids, which LAMMPS keeps in 64 bits: masked to 32, two
// ids 2^32 apart were one pair, and a real contact was dropped as "the other orientation").
std::uint64_t pair_key(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::min(a, b)));
  const auto hi = static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::max(a, b)));
  return (hi << 32) | lo;
}

}  // namespace

cg::Frame to_frame(const RawFrame& raw, const InteropConfig& io, const Eigen::Vector3d& gravity_dir) {
  const double L = io.length_scale(), T = io.time_scale(), M = io.mass_scale();
  const double V = L / T, F = io.force_scale();
  cg::Frame f;
  f.t = raw.t * T;
  const double lx = io.length_x.value_or(raw.hi.x() - raw.lo.x());
  const double ly = io.length_y.value_or(raw.hi.y() - raw.lo.y());
  if (!(lx > 0.0) || !(ly > 0.0))
    bad(raw.particle_file, raw.particle_header_line,
        fmt::format("box {} x {} in x and y is empty", lx, ly),
        "a periodic box, or interop.box = [L_x, L_y]");
  f.length_x = lx * L;
  f.length_y = ly * L;
  f.area = f.length_x * f.length_y;
  f.gravity = gravity_dir;  // |g| = 1 in scaled units

  const std::size_t n = raw.particles.size();
  if (n == 0)
    bad(raw.particle_file, raw.particle_header_line, "a frame without particles",
        "at least one particle in every frame");
  f.position.resize(n);
  f.velocity.resize(n);
  f.radius.resize(n);
  f.mass.resize(n);
  f.species.resize(n);
  std::unordered_map<long, int> index;
  index.reserve(2 * n);
  // Particles in id order, so that index k is the same particle in every frame whatever order
  // the code wrote them in (LAMMPS dumps are unsorted unless dump_modify sort id).
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return raw.particles[a].id < raw.particles[b].id;
  });
  for (std::size_t k = 0; k < n; ++k) {
    const RawParticle& p = raw.particles[order[k]];
    const auto it = io.species.find(p.species);
    if (it == io.species.end()) {
      std::string known;
      for (const auto& [s, role] : io.species)
        known += (known.empty() ? "" : ", ") + std::to_string(s);
      bad(raw.particle_file, p.line,
          fmt::format("unknown species {} (not in interop.species)", p.species),
          known.empty()
              ? std::string("interop.species = { \"N\" = \"small\" | \"large\" | \"base\" }")
              : known);
    }
    if (!(p.radius > 0.0))
      bad(raw.particle_file, p.line, fmt::format("radius {} of particle {}", p.radius, p.id),
          "> 0");
    if (!index.emplace(p.id, static_cast<int>(k)).second)
      bad(raw.particle_file, p.line, fmt::format("particle id {} appears twice in one frame", p.id),
          "unique ids");
    int role = it->second;
    if (io.fixed_below && p.position.z() < *io.fixed_below) role = base;
    f.species[k] = role;
    f.position[k] = p.position * L;
    f.velocity[k] = p.velocity * V;
    f.radius[k] = p.radius * L;
    const double m = p.mass >= 0.0 ? p.mass
                                   : io.density_of(p.species) * 4.0 / 3.0 * std::numbers::pi *
                                         p.radius * p.radius * p.radius;
    f.mass[k] = m * M;
  }

  // The scaled unit of length is the small diameter: the mapped species and the config's d_s
  // must make it so. An SI config on a dump in LJ units gave particles of 250 d_s, and a swapped
  // small/large map flipped the sign of B, both silently (hostile-input hunt).
  {
    double sum[2] = {0.0, 0.0};
    long count[2] = {0, 0};
    for (std::size_t k = 0; k < n; ++k)
      if (f.species[k] == small || f.species[k] == large) {
        sum[f.species[k]] += 2.0 * f.radius[k];
        ++count[f.species[k]];
      }
    const double d_small = count[small] ? sum[small] / count[small] : 1.0;
    if (!(d_small >= 0.5 && d_small <= 2.0))
      bad(raw.particle_file, raw.particle_header_line,
          fmt::format("the particles mapped to \"small\" have a mean diameter of {:.4g} d_s "
                      "(file diameter {:.4g} against d_s = {:.4g}): the scaled unit is the small "
                      "diameter",
                      d_small, d_small * io.d_s, io.d_s),
          "interop.d_s (or dem.units.d_s) in the dump's own length unit, the small particles' "
          "diameter within a factor 2");
    // Equal sizes are a scene (size ratio 1, tagged tracers); smaller "large" ones are a swap.
    if (count[small] && count[large] && sum[large] / count[large] < d_small * (1.0 - 1e-9))
      bad(raw.particle_file, raw.particle_header_line,
          fmt::format("the particles mapped to \"large\" (mean diameter {:.4g} d_s) are smaller "
                      "than those mapped to \"small\" ({:.4g} d_s)",
                      sum[large] / count[large], d_small),
          "interop.species mapping the larger particles' type to \"large\"");
  }

  // Each touching pair once, whichever orientations the file lists; walls once per particle
  // and wall line (a particle may touch the base wall at one point only in a chute).
  std::unordered_set<std::uint64_t> seen;
  seen.reserve(raw.contacts.size());
  f.contacts.reserve(raw.contacts.size());
  for (const RawContact& c : raw.contacts) {
    if (c.id_i == c.id_j)  // its separation, 0, "matches": the stress would be NaN
      bad(raw.contact_file, c.line, fmt::format("contact of particle {} with itself", c.id_i),
          "two different particles, or a particle and the wall");
    const auto ii = index.find(c.id_i);
    if (ii == index.end())
      bad(raw.contact_file, c.line,
          fmt::format("contact names particle {}, not in the frame", c.id_i),
          "ids of the particle file's frame at the same time");
    cg::Contact out;
    out.i = ii->second;
    out.force = c.force * F;
    if (c.id_j == RawContact::wall) {
      out.j = cg::Contact::floor_wall;
    } else {
      const auto jj = index.find(c.id_j);
      if (jj == index.end())
        bad(raw.contact_file, c.line,
            fmt::format("contact names particle {}, not in the frame", c.id_j),
            "ids of the particle file's frame at the same time");
      out.j = jj->second;
      if (!seen.insert(pair_key(out.i, out.j)).second) continue;  // the other orientation
    }
    if (c.has_point) {
      out.point = c.point * L;
    } else if (out.j == cg::Contact::floor_wall) {
      bad(raw.contact_file, c.line, "wall contact without a contact point", "a contact point");
    } else {
      // DESIGN §2 contact point from the centres (j's image nearest to i) and the radii. The
      // file's x_i - x_j must be that of the two particles it names: a row of one compute paired
      // with a row of another would otherwise pass silently.
      const Eigen::Vector3d r_i = f.position[out.i];
      const Eigen::Vector3d d = f.nearest_image(r_i - f.position[out.j]);
      const double reach = f.radius[out.i] + f.radius[out.j];
      if ((d - c.branch * L).cwiseAbs().maxCoeff() > 1e-3 * reach)
        bad(raw.contact_file, c.line,
            fmt::format("x_i - x_j = ({}, {}, {}) is not that of particles {} and {} at this time",
                        c.branch.x(), c.branch.y(), c.branch.z(), c.id_i, c.id_j),
            "rows of property/local and pair/local from the same dump local");
      out.point = cg::contact_point(r_i, f.radius[out.i], r_i - c.branch * L, f.radius[out.j]);
    }
    f.contacts.push_back(out);
  }
  return f;
}

}  // namespace sift::coupling::interop
