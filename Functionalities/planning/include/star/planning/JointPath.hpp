#pragma once
// JOINT motions around obstacles: the straight joint-space segment when it is clear, else a path
// from a motion-planning functionality (MotionPlanningInterface: which plugin is the cfg's
// choice), each segment re-checked, timed within the limits and checked whole as the driver
// checks a received trajectory. Every failure is named (MotionPlanningStatus).
#include <vector>

#include "star/ArmKinematicsInterface.hpp"
#include "star/CollisionInterface.hpp"
#include "star/Logging.hpp"
#include "star/MotionPlanningInterface.hpp"
#include "star/planning/BlendedPath.hpp"

namespace star::planning {

// Where a JOINT motion goes: joint values, or a tool pose (then the in-limit IK branches, nearest
// to the start first).
struct JointGoal {
  bool isPose = false;
  std::vector<double> joints;
  Transform3D pose;
  static JointGoal ofJoints(std::vector<double> q) { return {false, std::move(q), {}}; }
  static JointGoal ofPose(const Transform3D& t) { return {true, {}, t}; }
};

// A JOINT motion's path, how it was found and how it was timed.
struct JointPath {
  std::vector<std::vector<double>> waypoints;  // start and goal included; 2: the straight segment
  MotionPlanningReport report;                 // planner "straight" when no search was needed
  BlendReport timing;  // where it stops (planJointMotionAround; empty before it is timed)
};

// A path from q to the joint configuration `goal`: the straight segment when c.checkMotion finds
// it clear (also out of a start collision the segment leaves, as the driver allows), else the
// planner's, every segment of it re-checked. A start or goal in collision is named before any
// search.
MotionPlanningResult planJointPath(CollisionInterface& c, MotionPlanningInterface& planner,
                                   const JointLimits& limits, const std::vector<double>& q,
                                   const std::vector<double>& goal, JointPath& out);

// The same to a tool pose: of the in-limit IK branches, nearest first, the first whose straight
// segment is clear; else the first clear one the planner finds a path to. NoClearGoal when
// every branch collides at the goal.
MotionPlanningResult planJointPathToPose(ArmKinematicsInterface& k, CollisionInterface& c,
                                         MotionPlanningInterface& planner,
                                         const std::vector<double>& q, const Transform3D& target,
                                         JointPath& out);

// A path timed stopping at every waypoint: each segment a phase-synchronised rest-to-rest JOINT
// motion (jointSpaceTrajectory, jerk-limited when the limits have jerks), so that every point lies
// on a checked segment. Points every dt and where the jerk changes. What a stretch of a blended
// path falls back to where it must stop (BlendedPath.hpp), and its baseline.
manipulation_msgs::JointTrajectory timeJointPath(const std::vector<std::vector<double>>& waypoints,
                                                 const JointLimits& limits, double limitMargin,
                                                 double dt);

// All of it as the driver and star-kinematics plan a JOINT motion: the path (to joints or a
// pose), its timing within k's limits and limitMargin() through the inner waypoints without a
// stop where a blend is clear (timeJointPathAround), and the trajectory checked whole as the
// driver checks a received one. Ok with `out` and `path` filled (path.timing: where it stops).
MotionPlanningResult planJointMotionAround(ArmKinematicsInterface& k, CollisionInterface& c,
                                           MotionPlanningInterface& planner,
                                           const std::vector<double>& q, const JointGoal& goal,
                                           double dt, manipulation_msgs::JointTrajectory& out,
                                           JointPath& path, const Logger* log = nullptr);

}  // namespace star::planning
