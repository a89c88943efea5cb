#pragma once
// The driver's last guard, for JointControlActivity: every received trajectory is checked whole
// (star/planning/CollisionCheck.hpp), and each setpoint again before it goes out. A trajectory
// that starts in collision is accepted only if it moves that pair apart; its setpoints then skip
// that pair.
#include <utility>
#include <vector>

#include "star/planning/CollisionCheck.hpp"

namespace star::arm_driver {

// The driver's last guard, for JointControlActivity: remembers what the running trajectory
// may leave, and checks setpoints without allocating (unless it refuses).
class SetpointGuard {
 public:
  // For a received trajectory; on success it becomes the running one's allowance.
  Status accept(const ArmKinematicsInterface& k, CollisionInterface& c,
                const manipulation_msgs::JointTrajectory& t, const Logger* log = nullptr) {
    std::pair<int, int> leaving{CollisionResult::kNone, CollisionResult::kNone};
    Status why = planning::collisionRefusal(k, c, t, &leaving, log);
    if (why) leaving_ = leaving;
    return why;
  }
  // Nothing skipped: a jog starts from wherever the arm is, with no trajectory's way out.
  void clearAllowance() { leaving_ = {CollisionResult::kNone, CollisionResult::kNone}; }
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
