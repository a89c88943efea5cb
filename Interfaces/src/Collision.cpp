#include <cmath>
#include <sstream>

#include "star/CollisionInterface.hpp"

namespace star {

const char* toString(CollisionStatus s) {
  switch (s) {
    case CollisionStatus::Clear:
      return "clear";
    case CollisionStatus::Collision:
      return "collision";
    case CollisionStatus::InvalidInput:
      return "invalid input";
  }
  return "?";
}

const std::string& CollisionInterface::bodyName(int index) const {
  static const std::string none = "(none)";
  const auto& b = bodies();
  return index >= 0 && static_cast<size_t>(index) < b.size() ? b[static_cast<size_t>(index)] : none;
}

std::string CollisionInterface::describe(const TrajectoryCollisionResult& r) const {
  std::ostringstream os;
  if (r.startInCollision) os << "the start is in collision (" << describe(r.start) << "); ";
  if (r.result.clear()) {
    os << (r.startInCollision ? "the motion moves them apart" : "clear");
    return os.str();
  }
  if (r.result.code == CollisionStatus::InvalidInput) {
    os << describe(r.result);
    if (r.waypoint > 0) os << " at waypoint " << r.waypoint << " of " << r.waypoints;
    return os.str();
  }
  if (r.startInCollision && r.result.samePair(r.start.first, r.start.second))
    os << "the motion does not move them apart: ";
  os << describe(r.result) << " at waypoint " << r.waypoint << " of " << r.waypoints;
  if (r.result.fraction > 0 && r.waypoint < r.waypoints)
    os << " (on the way to waypoint " << r.waypoint + 1 << ")";
  os.precision(3);
  os << ", " << 100 * r.pathFraction << " % of the path";
  return os.str();
}

Status chainMismatch(const ArmKinematicsInterface& kinematics,
                     const CollisionInterface& collision) {
  const auto& kn = kinematics.jointNames();
  const auto& cn = collision.jointNames();
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& n : v) s += (s.empty() ? "" : " ") + n;
    return s;
  };
  if (kn != cn)
    return Status::Failure("the collision functionality's chain has joints [" + list(cn) +
                           "], the kinematics' has [" + list(kn) +
                           "]: both must model the same arm (the collision functionality's "
                           "Urdf, BaseLink and TipLink)");
  return Status::Ok();
}

}  // namespace star
