#include "sift/dem/scene/chute_scene.hpp"

#include "sift/dem/box.hpp"
#include "sift/dem/gravity.hpp"
#include "sift/dem/integrate/step_stability.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sift::dem {
namespace {

// Sphere (or disc) centres in a periodic-in-x,y box, binned for random sequential addition.
class PlacementGrid {
 public:
  PlacementGrid(double length, double width, double z0, double cell)
      : lx_(length), ly_(width), z0_(z0) {
    nx_ = std::max(1, static_cast<int>(length / cell));
    ny_ = std::max(1, static_cast<int>(width / cell));
    cx_ = length / nx_;
    cy_ = width / ny_;
    cz_ = cell;
  }

  // True if a sphere of radius a at p overlaps none of the spheres placed so far.
  bool free(const Eigen::Vector3d& p, double a) const {
    const int ix = cell_x(p.x()), iy = cell_y(p.y()), iz = cell_z(p.z());
    for (int dz = -1; dz <= 1; ++dz) {
      const int kz = iz + dz;
      if (kz < 0 || kz >= static_cast<int>(cells_.size() / (nx_ * ny_))) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int kx = (ix + dx + nx_) % nx_, ky = (iy + dy + ny_) % ny_;
          for (int k : cells_[(kz * ny_ + ky) * nx_ + kx]) {
            const double ddx = Box::nearest(p.x() - pos_[k].x(), lx_);
            const double ddy = Box::nearest(p.y() - pos_[k].y(), ly_);
            const double ddz = p.z() - pos_[k].z();
            const double s = a + rad_[k];
            if (ddx * ddx + ddy * ddy + ddz * ddz < s * s) return false;
          }
        }
    }
    return true;
  }

  void add(const Eigen::Vector3d& p, double a) {
    const int iz = cell_z(p.z());
    const std::size_t need = static_cast<std::size_t>(iz + 1) * nx_ * ny_;
    if (cells_.size() < need) cells_.resize(need);
    cells_[(iz * ny_ + cell_y(p.y())) * nx_ + cell_x(p.x())].push_back(static_cast<int>(pos_.size()));
    pos_.push_back(p);
    rad_.push_back(a);
  }

 private:
  int cell_x(double x) const { return std::clamp(static_cast<int>(x / cx_), 0, nx_ - 1); }
  int cell_y(double y) const { return std::clamp(static_cast<int>(y / cy_), 0, ny_ - 1); }
  int cell_z(double z) const { return std::max(0, static_cast<int>((z - z0_) / cz_)); }

  double lx_, ly_, z0_, cx_ = 1, cy_ = 1, cz_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> cells_;
  std::vector<Eigen::Vector3d> pos_;
  std::vector<double> rad_;
};

}  // namespace

long long base_particle_target(const DemParams& p) {
  const double area = p.length * p.width;
  const double slab = p.base_layers - 1.0;
  const double n = p.base_layers == 1
                       ? p.base_coverage * rsa_jamming_area_fraction * area / (M_PI / 4.0)
                       : p.base_coverage * rsa_jamming_volume_fraction * area * (slab + 1.0) /
                             (M_PI / 6.0);
  return n < 9e18 ? std::llround(n) : static_cast<long long>(9e18);
}

double settled_depth(const DemParams& p) {
  const double v_flow =
      (p.n_small + p.n_large * std::pow(p.size_ratio, 3)) * M_PI / 6.0;  // volume, d_s^3
  return v_flow / (0.6 * p.length * p.width);
}

double weight_overlap_bound(const DemParams& p) {
  const double depth = settled_depth(p);
  // k_n of two small particles (reduced mass 1/2; LinearSpringDashpot) over m_s g = 1.
  const double lr = std::log(p.restitution);
  const double kn = 0.5 * (M_PI * M_PI + lr * lr) / (p.contact_time * p.contact_time);
  return depth / kn;
}

std::vector<ScenePrecondition> check_chute_scene(const DemParams& p) {
  std::vector<ScenePrecondition> out;
  auto add = [&](const char* f, std::string problem, std::string allowed, double bound = 0.0) {
    out.push_back({f, std::move(problem), std::move(allowed), bound});
  };
  if (p.n_small < 0 || p.n_large < 0) add("n_small", "a negative particle count", ">= 0");
  if (p.n_small + static_cast<long long>(p.n_large) < 1) add("n_small", "no flowing particles", ">= 1 in all");
  if (!(p.size_ratio >= 1.0)) add("size_ratio", "below 1", ">= 1");
  if (!(p.base_coverage > 0.0 && p.base_coverage <= 1.0)) add("base_coverage", "out of range", "(0, 1]");
  if (p.base_layers < 1) add("base_layers", "below 1", ">= 1");
  if (!(p.fill_fraction > 0.0 && p.fill_fraction <= max_fill_fraction))
    add("fill_fraction", "random sequential addition cannot reach it",
        "(0, 0.35]");
  // The conditional minimum image of the pair loops needs every listed pair, up to the next
  // build, closer than half the box (Engine).
  const double min_side = 2.0 * (p.size_ratio + 2.0 * p.skin);
  if (!(p.length > min_side))
    add("length", "box too short for the periodic neighbour search", "> 2 (d_l + 2 skin)", min_side);
  if (!(p.width > min_side))
    add("width", "box too narrow for the periodic neighbour search", "> 2 (d_l + 2 skin)", min_side);
  // Contacts too soft for gravity (in an SI case, gravity = 1e308 makes every contact so):
  // the layer would sink through itself.
  if (p.contact_time > 0.0 && p.restitution > 0.0 && p.restitution <= 1.0 && p.length > 0.0 &&
      p.width > 0.0) {
    const double w = weight_overlap_bound(p);
    if (!(w <= max_weight_overlap)) {
      const double tc_max = p.contact_time * std::sqrt(max_weight_overlap / w);
      add("contact_time",
          fmt::format("contacts too soft for the layer's weight under gravity: a particle at the "
                      "bottom carrying the column above it would overlap {:.3g} of d_s (more "
                      "than {:g})",
                      w, max_weight_overlap),
          "a shorter contact time (stiffer contacts), at most", 0.0);
      out.back().time_bound = tc_max;
      out.back().engine_only = true;
    }
  }
  // The step must be stable for a dense packing's stiffest damped modes, which strong damping
  // (small restitution, large tangential damping) destabilises long before t_c/10 does;
  // allow_large_time_step lifts this guard as it lifts t_c/10 (Engine).
  if (!p.allow_large_time_step) {
    const StepStability s = packing_step_stability(p);
    if (!s.stable)
      add("time_step",
          fmt::format("the step is unstable for a dense packing's stiffest {} contact modes at "
                      "restitution {:g}, tangential_stiffness_ratio {:g} and "
                      "tangential_damping_ratio {:g}: they grow by {:.3g}x per step (a blow-up "
                      "within a few contact times; integrate/step_stability.hpp)",
                      s.part, p.restitution, p.tangential_stiffness_ratio,
                      p.tangential_damping_ratio, s.radius),
          s.max_step_fraction > 0.0
              ? fmt::format("<= contact_time/{:.4g} with these contact parameters (\"tc/N\" with "
                            "N >= {:.0f}), or a larger restitution or smaller tangential ratios, "
                            "or allow_large_time_step = true to run anyway",
                            1.0 / s.max_step_fraction, std::ceil(1.0 / s.max_step_fraction))
              : std::string("a larger restitution or smaller tangential ratios"));
    if (!s.stable) out.back().engine_only = true;
  }
  return out;
}

Scene make_chute_scene(const DemParams& p, Rng& rng) {
  for (const auto& bad : check_chute_scene(p))
    throw std::invalid_argument(std::string(bad.field) + ": " + bad.problem + " (allowed: " +
                                bad.allowed + ")");

  Scene s;
  s.length = p.length;
  s.width = p.width;
  s.gravity = gravity_direction(p.angle_deg);
  s.floor_wall = true;
  const double area = p.length * p.width;
  const double a_s = 0.5, a_l = 0.5 * p.size_ratio;

  // Base: small discs on z = 0 by RSA up to base_coverage of the jamming limit; with
  // base_layers > 1, a disordered slab of small spheres with centres in [0, base_layers - 1]
  // by 3D RSA at base_coverage of its jamming fraction (0.38, Torquato et al. 2006).
  std::vector<Eigen::Vector3d> base;
  {
    PlacementGrid grid(p.length, p.width, -0.5, 1.0);
    const double slab = p.base_layers - 1.0;
    const long long target = base_particle_target(p);
    const long long max_attempts = 2000 * std::max<long long>(target, 1);
    for (long long attempt = 0; attempt < max_attempts && static_cast<long long>(base.size()) < target;
         ++attempt) {
      const double z = slab > 0.0 ? rng.uniform(0.0, slab) : 0.0;
      const Eigen::Vector3d c(rng.uniform(0.0, p.length), rng.uniform(0.0, p.width), z);
      if (grid.free(c, a_s)) {
        grid.add(c, a_s);
        base.push_back(c);
      }
    }
  }
  double base_top = 0.0;
  for (const auto& b : base) base_top = std::max(base_top, b.z());

  // Flowing particles: 3D RSA at fill_fraction in a layer starting just clear of the base; the
  // large ones go in first (they are the harder to fit), the layer grows if RSA stalls.
  const double v_flow = p.n_small * M_PI / 6.0 + p.n_large * M_PI / 6.0 * std::pow(p.size_ratio, 3);
  const double z_lo = base_top + a_s + a_l + 1e-3;
  double height = std::max(v_flow / (p.fill_fraction * area), 2.0 * a_l);
  PlacementGrid grid(p.length, p.width, z_lo - a_l, 2.0 * a_l);
  auto place = [&](int count, double a) {
    std::vector<Eigen::Vector3d> out;
    out.reserve(count);
    while (static_cast<int>(out.size()) < count) {
      bool placed = false;
      for (int attempt = 0; attempt < 20000 && !placed; ++attempt) {
        const Eigen::Vector3d c(rng.uniform(0.0, p.length), rng.uniform(0.0, p.width),
                                z_lo + rng.uniform(0.0, height));
        if (grid.free(c, a)) {
          grid.add(c, a);
          out.push_back(c);
          placed = true;
        }
      }
      if (!placed) height *= 1.1;
    }
    return out;
  };
  const auto large = place(p.n_large, a_l);
  const auto small = place(p.n_small, a_s);

  for (const auto& c : small) s.position.push_back(c), s.species.push_back(0);
  for (const auto& c : large) s.position.push_back(c), s.species.push_back(1);
  for (const auto& c : base) s.position.push_back(c), s.species.push_back(2);
  s.velocity.assign(s.position.size(), Eigen::Vector3d::Zero());
  s.omega.assign(s.position.size(), Eigen::Vector3d::Zero());
  return s;
}

}  // namespace sift::dem
