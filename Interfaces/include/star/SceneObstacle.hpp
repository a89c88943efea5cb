#pragma once
// One obstacle of the scene a collision functionality checks against, in the robot's base frame
// (m, rad), as the scene file describes it (docs/collision.md). A view draws exactly these.
#include <array>
#include <string>

namespace star {

struct SceneObstacle {
  enum class Kind { Box, Cylinder, Sphere, HalfSpace };
  Kind kind = Kind::Box;
  std::string name;
  std::array<double, 3> size{0, 0, 0};  // box: x y z; cylinder: radius, length; sphere: radius
  std::array<double, 3> xyz{0, 0, 0}, rpy{0, 0, 0};  // a cylinder's axis is its z
  std::array<double, 3> normal{0, 0, 1};             // half-space, unit length
  double offset = 0;                                 // half-space: solid where normal . x < offset
};

}  // namespace star
