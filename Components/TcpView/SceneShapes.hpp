#pragma once
// The scene's obstacles as shapes to draw. A half-space has no extent: it is drawn as a thin
// square slab of `halfSpaceSide` on its surface, the solid side below.
#include <array>
#include <vector>

#include "star/SceneObstacle.hpp"
#include "star/view_msgs/Shapes.hpp"

namespace star::tcp_view {

struct SceneColours {
  std::array<float, 4> obstacle{0.9F, 0.45F, 0.1F, 0.6F};
  std::array<float, 4> halfSpace{0.55F, 0.55F, 0.55F, 0.5F};
};

inline constexpr double kHalfSpaceThickness = 0.005;  // m, below the surface

void sceneShapes(const std::vector<SceneObstacle>& obstacles, double halfSpaceSide,
                 const SceneColours& colours, std::vector<view_msgs::Shape>& out);

}  // namespace star::tcp_view
