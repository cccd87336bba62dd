#include "sift/coupling/pipeline/engine_frame.hpp"

namespace sift::coupling {

Frame engine_frame(const dem::Engine& engine, bool with_contacts) {
  Frame f;
  f.t = engine.time();
  f.length_x = engine.length();
  f.length_y = engine.width();
  f.area = engine.length() * engine.width();
  f.gravity = engine.gravity();
  f.position = engine.positions();
  f.velocity = engine.velocities();
  f.radius = engine.radii();
  f.mass = engine.masses();
  f.species = engine.species();
  if (with_contacts) {
    f.contacts.reserve(4 * f.position.size());
    engine.for_each_contact([&](int i, int j, const Eigen::Vector3d& force,
                                const Eigen::Vector3d& point) {
      f.contacts.push_back(Contact{i, j == dem::Engine::floor_wall_id ? Contact::floor_wall : j,
                                   force, point});
    });
  }
  return f;
}

}  // namespace sift::coupling
