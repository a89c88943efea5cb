#pragma once
// A JOINT path of waypoints timed without a stop at its inner waypoints: each corner rounded off
// by a blend (a curve inside the triangle of the corner and its two neighbouring segment points,
// tangent to both segments with no curvature where it joins them), timed as one motion within
// every joint's velocity, acceleration and jerk limits (trajectory::PathTiming, the line
// planner's timing), and checked whole with the collision functionality's continuous check. A
// blend leaves the checked straight segments: where the check finds one colliding, the arm stops
// at that waypoint instead (the two segments are the planner's, checked), and only there.
#include <cstddef>
#include <vector>

#include "star/ArmKinematicsInterface.hpp"
#include "star/CollisionInterface.hpp"
#include "star/Logging.hpp"

namespace star::planning {

// How a waypoint path was timed.
struct BlendReport {
  // The inner waypoints (indices into the path's waypoints) where the arm stops: a blend that
  // collided, a corner that turns back on itself, or a stretch where stopping is the faster.
  std::vector<size_t> stops;
  size_t collidingBlends = 0;     // of the stops, those whose blend the check found colliding
  double duration_s = 0;          // of the trajectory
  double stoppingDuration_s = 0;  // of the same path stopping at every inner waypoint
  size_t checks = 0;              // whole-trajectory collision checks made
};

// The waypoints timed, blended at every inner waypoint that `stopAt` does not mark (its size the
// waypoints'; the ends are stops whatever it says), at rest at both ends, exactly through the
// first and the last. A stretch between two stops that blends slower than it stops at each of its
// waypoints (a sharp turn that the uniform timing must take slowly), or that no timing keeps
// within the limits, stops instead: stopAt is updated. `corner`, if given, gets for each point of
// the trajectory the inner waypoint whose blend it belongs to, or is nearest (-1 on a stretch
// without a blend). Points every dt or closer.
manipulation_msgs::JointTrajectory timeBlendedPath(
    const std::vector<std::vector<double>>& waypoints, std::vector<bool>& stopAt,
    const JointLimits& limits, double limitMargin, double dt, std::vector<int>* corner = nullptr,
    double* stoppingDuration = nullptr);

// The waypoints (every straight segment between them clear by c.checkMotion) timed with blends,
// and the trajectory checked as the driver checks a received one: a blend the check finds
// colliding is replaced by a stop at its waypoint, and the rest is timed and checked again. Ok
// with `out` clear; else the collision of the path stopping at every waypoint, named.
Status timeJointPathAround(const ArmKinematicsInterface& k, CollisionInterface& c,
                           const std::vector<std::vector<double>>& waypoints, double dt,
                           manipulation_msgs::JointTrajectory& out, BlendReport& report,
                           const Logger* log = nullptr);

}  // namespace star::planning
