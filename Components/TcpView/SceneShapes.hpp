#pragma once
// The scene's obstacles as shapes to draw. A half-space has no extent: it is drawn as a thin
// square slab of `halfSpaceSide` on its surface, the solid side below.
#include <array>
#include <vector>

#include "star/SceneObstacle.hpp"
#include "star/view_msgs/Shapes.hpp"

namespace star::tcp_view {

struct SceneColours {
  std::array<float, 4> obstacle{};  // r g b a, from TcpView's properties
  std::array<float, 4> halfSpace{};
};

inline constexpr double kHalfSpaceThickness = 0.005;  // m, below the surface

void sceneShapes(const std::vector<SceneObstacle>& obstacles, double halfSpaceSide,
                 const SceneColours& colours, std::vector<view_msgs::Shape>& out);

}  // namespace star::tcp_view
