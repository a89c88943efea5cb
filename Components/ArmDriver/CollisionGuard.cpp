#include "CollisionGuard.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "JointMotion.hpp"

namespace star::arm_driver {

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

Status planJointMotion(ArmKinematicsInterface& k, CollisionInterface& c,
                       const std::vector<double>& q, const Transform3D& target, double step,
                       manipulation_msgs::JointTrajectory& out, const Logger* log) {
  std::vector<std::vector<double>> candidates;
  std::vector<double> seeded;
  const KinematicsResult first = k.computeInverseKinematics(target, seeded, q);
  if (first.ok()) candidates.push_back(seeded);
  std::vector<std::vector<double>> all;
  if (k.computeInverseKinematicsAll(target, all).ok())
    for (const auto& s : all) {
      const bool known = std::any_of(candidates.begin(), candidates.end(), [&](const auto& o) {
        for (size_t j = 0; j < o.size(); ++j)
          if (std::fabs(o[j] - s[j]) > 1e-6) return false;
        return true;
      });
      if (!known) candidates.push_back(s);
    }
  if (candidates.empty())
    return Status::Failure(std::string("no joint solution for the target: ") +
                           toString(first.code) + ": " + first.message);
  auto distance = [&](const std::vector<double>& s) {
    double d = 0;
    for (size_t j = 0; j < s.size(); ++j) d += (s[j] - q[j]) * (s[j] - q[j]);
    return d;
  };
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](const auto& a, const auto& b) { return distance(a) < distance(b); });
  std::string nearestRefusal;
  for (const auto& goal : candidates) {
    manipulation_msgs::JointTrajectory t =
        jointSpaceTrajectory(q, goal, k.limits(), k.limitMargin(), step);
    t.joint_names = k.jointNames();
    Status why = collisionRefusal(k, c, t, nullptr, log);
    if (why) {
      out = std::move(t);
      return why;
    }
    if (nearestRefusal.empty()) nearestRefusal = why.message();
  }
  std::ostringstream os;
  os << "every one of the " << candidates.size()
     << " in-limit joint solutions collides on the way; the nearest: " << nearestRefusal;
  return Status::Failure(os.str());
}

}  // namespace star::arm_driver
