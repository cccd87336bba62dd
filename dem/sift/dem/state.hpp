#pragma once
// The complete dynamic state of an Engine as plain vectors, for checkpoints. Restoring it into an
// Engine built from the same DemParams and continuing gives results bitwise identical to the
// uninterrupted run with the same thread count: it holds everything that decides the next steps,
// including the neighbour-list build (reference positions and the internal order it was built in)
// and the forces of the current step (velocity Verlet's next half kick uses them).
#include <array>
#include <cstdint>
#include <vector>

namespace sift::dem {

struct State {
  double t = 0.0;
  long long step = 0;
  long long rebuilds = 0;
  int threads = 1;
  // Per particle in public id order, 3 values each (x, y, z): N x 3 flattened row-major.
  std::vector<double> position, velocity, omega, force, torque;
  // Flowing particles only: positions at the last neighbour-list build (N_flow x 3, id order),
  // and the internal order at that build (internal index -> id).
  std::vector<double> reference_position;
  std::vector<int> order;
  // The reference flow of that build (FlowReference): its nodes z, V_x, V_y and the build's step.
  std::vector<double> flow_z, flow_vx, flow_vy;
  long long flow_step = 0;
  // The skin of that build (AdaptiveSkin); 0 where not stored (checkpoints from before the
  // adaptive skin): DemParams::skin.
  double skin = 0.0;
  // Tangential springs of touching pairs: the spring on the oriented pair (spring_i, spring_j)
  // (public ids), spring M x 3. Floor-wall springs per flowing particle (N_flow x 3, id order).
  std::vector<int> spring_i, spring_j;
  std::vector<double> spring;
  std::vector<double> wall_spring;
  std::array<std::uint64_t, 4> rng{};
};

}  // namespace sift::dem
