#pragma once
// The driver's use of the collision functionality: every planned or received trajectory is
// checked whole (each point and the motion between consecutive points), and each setpoint
// again before it goes out. A trajectory that starts in collision is accepted only if it moves
// that pair apart along its whole length; its setpoints then skip that pair.
#include <string>
#include <vector>

#include "star/ArmKinematicsInterface.hpp"
#include "star/CollisionInterface.hpp"
#include "star/Logging.hpp"

namespace star::arm_driver {

// Ok when `t` may run; else "collision: ..." naming the bodies, the waypoint and the
// fraction of the path. `leaving`, if given, gets the start pair a clear trajectory leaves
// (kNone when the start is clear); `log`, if given, is told when the start is in collision.
Status collisionRefusal(const ArmKinematicsInterface& k, CollisionInterface& c,
                        const manipulation_msgs::JointTrajectory& t,
                        std::pair<int, int>* leaving = nullptr, const Logger* log = nullptr);

// A JOINT motion to `target`: the in-limit IK solutions nearest to q first (the one seeded
// from q, then every branch the plugin enumerates), the first whose joint-space motion is
// clear, timed within k's limitMargin() of its limits. Ok with `out` filled; else why not.
Status planJointMotion(ArmKinematicsInterface& k, CollisionInterface& c,
                       const std::vector<double>& q, const Transform3D& target, double step,
                       manipulation_msgs::JointTrajectory& out, const Logger* log = nullptr);

// Ok unless the tool point of `target` lies inside an obstacle of c's scene (the table's
// half-space, a box, a cylinder, a sphere): then "the goal ... is under the table 'table'" or
// "... inside the box 'crate'", before any IK is tried (which would only say it found no
// solution).
Status goalInsideObstacle(const CollisionInterface& c, const Transform3D& target);

// The driver's last guard, for JointControlActivity: remembers what the running trajectory
// may leave, and checks setpoints without allocating (unless it refuses).
class SetpointGuard {
 public:
  // For a received trajectory; on success it becomes the running one's allowance.
  Status accept(const ArmKinematicsInterface& k, CollisionInterface& c,
                const manipulation_msgs::JointTrajectory& t, const Logger* log = nullptr) {
    std::pair<int, int> leaving{CollisionResult::kNone, CollisionResult::kNone};
    Status why = collisionRefusal(k, c, t, &leaving, log);
    if (why) leaving_ = leaving;
    return why;
  }
  Status check(CollisionInterface& c, const std::vector<double>& setpoint) const {
    const CollisionResult r =
        c.checkConfiguration(setpoint, CollisionQuery::Collision, leaving_.first, leaving_.second);
    if (r.clear()) return Status::Ok();
    return Status::Failure("setpoint refused: " + c.describe(r));
  }

 private:
  std::pair<int, int> leaving_{CollisionResult::kNone, CollisionResult::kNone};
};

}  // namespace star::arm_driver
