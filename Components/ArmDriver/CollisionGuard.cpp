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
