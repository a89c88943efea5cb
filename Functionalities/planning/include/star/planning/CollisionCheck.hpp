#pragma once
// A planner's and the driver's use of the collision functionality: a trajectory is checked
// whole (each point and the motion between consecutive points). One that starts in collision is
// accepted only if it moves that pair apart along its whole length (the way out).
#include <string>
#include <utility>

#include "star/ArmKinematicsInterface.hpp"
#include "star/CollisionInterface.hpp"
#include "star/Logging.hpp"

namespace star::planning {

// Ok when `t` may run; else "collision: ..." naming the bodies, the waypoint and the
// fraction of the path. `leaving`, if given, gets the start pair a clear trajectory leaves
// (kNone when the start is clear); `log`, if given, is told when the start is in collision.
Status collisionRefusal(const ArmKinematicsInterface& k, CollisionInterface& c,
                        const manipulation_msgs::JointTrajectory& t,
                        std::pair<int, int>* leaving = nullptr, const Logger* log = nullptr);

// Ok unless the tool point of `target` lies inside an obstacle of c's scene (the table's
// half-space, a box, a cylinder, a sphere): then "the goal ... is under the table 'table'" or
// "... inside the box 'crate'", before any IK is tried (which would only say it found no
// solution).
Status goalInsideObstacle(const CollisionInterface& c, const Transform3D& target);

}  // namespace star::planning
