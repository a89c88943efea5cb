#include "SceneShapes.hpp"

#include <cmath>

namespace star::tcp_view {

namespace {

// A rotation whose z axis is `n` (unit length); x and y are any perpendicular pair.
Transform3D::Matrix zAxisTo(const std::array<double, 3>& n) {
  // Cross n with the base axis it is least parallel to, so the cross product stays well sized.
  const std::array<double, 3> a =
      std::fabs(n[0]) < 0.9 ? std::array<double, 3>{1, 0, 0} : std::array<double, 3>{0, 1, 0};
  std::array<double, 3> y{n[1] * a[2] - n[2] * a[1], n[2] * a[0] - n[0] * a[2],
                          n[0] * a[1] - n[1] * a[0]};
  const double len = std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
  for (double& c : y) c /= len;
  const std::array<double, 3> x{y[1] * n[2] - y[2] * n[1], y[2] * n[0] - y[0] * n[2],
                                y[0] * n[1] - y[1] * n[0]};
  return {x[0], y[0], n[0], x[1], y[1], n[1], x[2], y[2], n[2]};
}

}  // namespace

void sceneShapes(const std::vector<SceneObstacle>& obstacles, double halfSpaceSide,
                 const SceneColours& colours, std::vector<view_msgs::Shape>& out) {
  out.clear();
  using K = SceneObstacle::Kind;
  using S = view_msgs::Shape::Kind;
  for (const SceneObstacle& o : obstacles) {
    view_msgs::Shape s;
    s.name = o.name;
    s.rgba = colours.obstacle;
    s.pose = Transform3D::fromXYZRPY(o.xyz[0], o.xyz[1], o.xyz[2], o.rpy[0], o.rpy[1], o.rpy[2]);
    switch (o.kind) {
      case K::Box:
        s.kind = S::Box;
        s.size = o.size;
        break;
      case K::Cylinder:
        s.kind = S::Cylinder;
        s.size = {2 * o.size[0], 2 * o.size[0], o.size[1]};
        break;
      case K::Sphere:
        s.kind = S::Sphere;
        s.size = {2 * o.size[0], 2 * o.size[0], 2 * o.size[0]};
        break;
      case K::HalfSpace: {
        s.kind = S::Box;
        s.size = {halfSpaceSide, halfSpaceSide, kHalfSpaceThickness};
        s.rgba = colours.halfSpace;
        // The slab's top face lies on the surface normal . x = offset.
        const double d = o.offset - kHalfSpaceThickness / 2;
        s.pose =
            Transform3D({o.normal[0] * d, o.normal[1] * d, o.normal[2] * d}, zAxisTo(o.normal));
        break;
      }
    }
    out.push_back(std::move(s));
  }
}

}  // namespace star::tcp_view
