#include "sift/coupling/pipeline/engine_frame.hpp"

#include <cmath>

namespace sift::coupling {

void engine_frame(const dem::Engine& engine, cg::Frame& f, bool with_contacts) {
  f.t = engine.time();
  f.length_x = engine.length();
  f.length_y = engine.width();
  f.area = engine.length() * engine.width();
  f.gravity = engine.gravity();
  // Straight from the engine's internal arrays into id order (Engine::positions() and the like
  // would build a fresh vector each).
  // The engine wraps positions into the box only at neighbour-list builds (between them a fast
  // particle may be up to a quarter box outside); frames carry them wrapped into [0, L).
  const double L = engine.length(), W = engine.width();
  auto wrap = [](double x, double side) {
    const double r = x - side * std::floor(x / side);
    return r < side ? r : 0.0;  // -tiny would round to side itself
  };
  const dem::Particles& p = engine.particles();
  const std::size_t n = p.size();
  f.position.resize(n);
  f.velocity.resize(n);
  f.radius.resize(n);
  f.mass.resize(n);
  f.species.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(p.id[k]);
    f.position[i] = {wrap(p.x[k], L), wrap(p.y[k], W), p.z[k]};
    f.velocity[i] = {p.vx[k], p.vy[k], p.vz[k]};
    f.radius[i] = p.radius[k];
    f.mass[i] = p.mass[k];
    f.species[i] = p.species[k];
  }
  f.contacts.clear();
  if (with_contacts) {
    f.contacts.reserve(4 * n);
    engine.for_each_contact([&](int i, int j, const Eigen::Vector3d& force,
                                const Eigen::Vector3d& point) {
      const Eigen::Vector3d at(wrap(point.x(), L), wrap(point.y(), W), point.z());
      f.contacts.push_back(cg::Contact{i, j == dem::Engine::floor_wall_id ? cg::Contact::floor_wall : j,
                                   force, at});
    });
  }
}

cg::Frame engine_frame(const dem::Engine& engine, bool with_contacts) {
  cg::Frame f;
  engine_frame(engine, f, with_contacts);
  return f;
}

}  // namespace sift::coupling
