#include "star/planning/CollisionCheck.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace star::planning {

Status collisionRefusal(const ArmKinematicsInterface& k, CollisionInterface& c,
                        const manipulation_msgs::JointTrajectory& t, std::pair<int, int>* leaving,
                        const Logger* log) {
  if (Status bad = chainMismatch(k, c); !bad) return bad.prefixed("collision check");
  const TrajectoryCollisionResult r = c.checkTrajectory(t);
  if (!r.clear())
    return Status::Failure(std::string(toString(KinematicsStatus::Collision)) + ": " +
                           c.describe(r));
  if (r.startInCollision && log && *log) (*log)->warn("{}: allowed, the way out", c.describe(r));
  if (leaving) {
    *leaving = r.startInCollision ? std::make_pair(r.start.first, r.start.second)
                                  : std::make_pair(CollisionResult::kNone, CollisionResult::kNone);
  }
  return Status::Ok();
}

namespace {

// How far `p` lies inside `o` (m, > 0 inside), in the obstacle's own frame.
double depthInside(const SceneObstacle& o, const Transform3D::Vector& p) {
  if (o.kind == SceneObstacle::Kind::HalfSpace)
    return o.offset - (o.normal[0] * p[0] + o.normal[1] * p[1] + o.normal[2] * p[2]);
  const Transform3D pose =
      Transform3D::fromXYZRPY(o.xyz[0], o.xyz[1], o.xyz[2], o.rpy[0], o.rpy[1], o.rpy[2]);
  // The point in the obstacle's frame: R^T (p - t).
  Transform3D::Vector d{p[0] - o.xyz[0], p[1] - o.xyz[1], p[2] - o.xyz[2]}, l{0, 0, 0};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      l[static_cast<size_t>(i)] += pose.r(k, i) * d[static_cast<size_t>(k)];
  switch (o.kind) {
    case SceneObstacle::Kind::Box:
      return std::min({o.size[0] / 2 - std::fabs(l[0]), o.size[1] / 2 - std::fabs(l[1]),
                       o.size[2] / 2 - std::fabs(l[2])});
    case SceneObstacle::Kind::Cylinder:
      return std::min(o.size[0] - std::hypot(l[0], l[1]), o.size[1] / 2 - std::fabs(l[2]));
    case SceneObstacle::Kind::Sphere:
      return o.size[0] - std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
    case SceneObstacle::Kind::HalfSpace:
      break;
  }
  return -1;
}

const char* kindName(SceneObstacle::Kind k) {
  switch (k) {
    case SceneObstacle::Kind::Box:
      return "box";
    case SceneObstacle::Kind::Cylinder:
      return "cylinder";
    case SceneObstacle::Kind::Sphere:
      return "sphere";
    case SceneObstacle::Kind::HalfSpace:
      return "half-space";
  }
  return "obstacle";
}

}  // namespace

Status goalInsideObstacle(const CollisionInterface& c, const Transform3D& target) {
  const Transform3D::Vector& p = target.position();
  for (const SceneObstacle& o : c.obstacles()) {
    const double depth = depthInside(o, p);
    if (!(depth > 0)) continue;
    std::ostringstream os;
    os << "the goal's tool point (" << p[0] << ", " << p[1] << ", " << p[2] << ") m is ";
    if (o.kind == SceneObstacle::Kind::HalfSpace)
      os << "under the table '" << o.name << "' (the scene's half-space, " << depth
         << " m below its surface)";
    else
      os << "inside the " << kindName(o.kind) << " '" << o.name << "' of the scene (" << depth
         << " m from its surface)";
    return Status::Failure(os.str() + ": no motion can reach it");
  }
  return Status::Ok();
}

}  // namespace star::planning
