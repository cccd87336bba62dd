#pragma once
// A scene: the particles an engine starts from and the box they live in. The chute scene is
// built from DemParams (make_chute_scene); tests build small scenes by hand.
#include <Eigen/Core>
#include <vector>

namespace sift::dem {

struct Scene {
  double length = 20.0;  // L_x, periodic
  double width = 5.0;    // L_y, periodic
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -1.0);
  bool floor_wall = true;  // the flat frictional wall at z = 0
  // Per particle; species 0 small, 1 large, 2 base (fixed). Flowing particles must come first,
  // small before large, then base: the index here is the particle's public id.
  std::vector<Eigen::Vector3d> position, velocity, omega;
  std::vector<int> species;
};

}  // namespace sift::dem
