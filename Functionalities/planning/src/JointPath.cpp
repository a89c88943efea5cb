#include "star/planning/JointPath.hpp"

#include <sstream>
#include <utility>

#include "star/planning/JointMotion.hpp"

namespace star::planning {

namespace {

MotionPlanningResult failure(MotionPlanningStatus code, std::string why) {
  MotionPlanningResult r;
  r.code = code;
  r.message = std::move(why);
  return r;
}

// Ok and the straight segment in `out` when it is clear; else the start's or the goal's
// collision named, or Success with `clearEnds` set (the segment collides between clear ends:
// a search may find a way around).
MotionPlanningResult straightSegment(CollisionInterface& c, const std::vector<double>& q,
                                     const std::vector<double>& goal, JointPath& out,
                                     bool& clearEnds) {
  clearEnds = false;
  const CollisionResult start = c.checkConfiguration(q);
  if (start.code == CollisionStatus::InvalidInput)
    return failure(MotionPlanningStatus::InvalidInput, "the start: " + c.describe(start));
  // Out of a collision only along a segment that leaves it, as the driver accepts a trajectory.
  const CollisionResult seg = c.checkMotion(q, goal, start.first, start.second);
  if (seg.clear()) {
    out.waypoints = {q, goal};
    out.report.planner = "straight";
    return {};
  }
  if (seg.code == CollisionStatus::InvalidInput)
    return failure(MotionPlanningStatus::InvalidInput, "the motion: " + c.describe(seg));
  if (start.colliding())
    return failure(MotionPlanningStatus::StartInCollision,
                   "the start collides (" + c.describe(start) +
                       ") and the straight way to the goal does not leave it: " + c.describe(seg));
  const CollisionResult end = c.checkConfiguration(goal);
  if (!end.clear())
    return failure(end.colliding() ? MotionPlanningStatus::GoalInCollision
                                   : MotionPlanningStatus::InvalidInput,
                   "the goal collides: " + c.describe(end));
  clearEnds = true;
  return {};
}

// Every segment of a planner's path, checked again with the driver's check: a plugin is trusted
// with the search, not with the result.
MotionPlanningResult recheck(CollisionInterface& c, const std::vector<std::vector<double>>& w) {
  for (size_t i = 0; i + 1 < w.size(); ++i) {
    const CollisionResult r = c.checkMotion(w[i], w[i + 1]);
    if (!r.clear()) {
      std::ostringstream os;
      os << "the planner's path collides on its segment " << i + 1 << " of " << w.size() - 1 << ": "
         << c.describe(r);
      return failure(MotionPlanningStatus::NoPathFound, os.str());
    }
  }
  return {};
}

}  // namespace

MotionPlanningResult planJointPath(CollisionInterface& c, MotionPlanningInterface& planner,
                                   const JointLimits& limits, const std::vector<double>& q,
                                   const std::vector<double>& goal, JointPath& out) {
  out = {};
  for (const auto& [v, what] : {std::pair{&q, "the start"}, std::pair{&goal, "the goal"}})
    if (Status bad = checkJointLimits(limits, *v, what); !bad)
      return failure(MotionPlanningStatus::InvalidInput, bad.message());
  bool clearEnds = false;
  if (MotionPlanningResult r = straightSegment(c, q, goal, out, clearEnds); !r.ok() || !clearEnds)
    return r;
  MotionPlanningResult r = planner.planPath(c, limits, q, goal, out.waypoints);
  out.report = r.report;
  if (!r.ok()) {
    out.waypoints.clear();
    return r;
  }
  if (out.waypoints.size() < 2 || out.waypoints.front() != q || out.waypoints.back() != goal) {
    out.waypoints.clear();
    return failure(MotionPlanningStatus::NoPathFound,
                   "the planner's path does not run from the start to the goal");
  }
  MotionPlanningResult checked = recheck(c, out.waypoints);
  checked.report = out.report;
  if (!checked.ok()) out.waypoints.clear();
  return checked;
}

MotionPlanningResult planJointPathToPose(ArmKinematicsInterface& k, CollisionInterface& c,
                                         MotionPlanningInterface& planner,
                                         const std::vector<double>& q, const Transform3D& target,
                                         JointPath& out) {
  out = {};
  std::string none;
  const std::vector<std::vector<double>> branches = jointSolutionsNearestFirst(k, q, target, none);
  if (branches.empty()) return failure(MotionPlanningStatus::NoClearGoal, none);
  std::vector<const std::vector<double>*> clear;
  std::string nearestCollision;
  for (const auto& b : branches) {
    const CollisionResult r = c.checkConfiguration(b);
    if (r.clear())
      clear.push_back(&b);
    else if (nearestCollision.empty())
      nearestCollision = c.describe(r);
  }
  if (clear.empty())
    return failure(
        MotionPlanningStatus::NoClearGoal,
        "no IK branch is free of collision: every one of the " + std::to_string(branches.size()) +
            " in-limit joint solutions of the goal collides; the nearest: " + nearestCollision);
  // The nearest clear straight segment first: no search when none is needed.
  MotionPlanningResult nearest;
  for (const std::vector<double>* b : clear) {
    bool clearEnds = false;
    MotionPlanningResult r = straightSegment(c, q, *b, out, clearEnds);
    if (r.ok() && !clearEnds) return r;
  }
  for (size_t i = 0; i < clear.size(); ++i) {
    MotionPlanningResult r = planJointPath(c, planner, k.limits(), q, *clear[i], out);
    if (r.ok()) return r;
    if (i == 0) nearest = r;
  }
  if (clear.size() > 1)
    nearest.message =
        "none of the " + std::to_string(clear.size()) +
        " clear IK branches of the goal could be reached; the nearest: " + nearest.message;
  return nearest;
}

manipulation_msgs::JointTrajectory timeJointPath(const std::vector<std::vector<double>>& waypoints,
                                                 const JointLimits& limits, double limitMargin,
                                                 double dt) {
  manipulation_msgs::JointTrajectory out;
  for (size_t i = 0; i + 1 < waypoints.size(); ++i) {
    manipulation_msgs::JointTrajectory seg =
        jointSpaceTrajectory(waypoints[i], waypoints[i + 1], limits, limitMargin, dt);
    const double offset = out.points.empty() ? 0.0 : out.points.back().time_from_start;
    // Exactly the waypoint (q0 + 1 * (q1 - q0) may differ in the last bit): the next segment
    // starts there, and the last is the goal.
    seg.points.back().positions = waypoints[i + 1];
    // Each segment starts at rest where the last one ended: its first point is that end.
    for (size_t p = out.points.empty() ? 0 : 1; p < seg.points.size(); ++p) {
      seg.points[p].time_from_start += offset;
      out.points.push_back(std::move(seg.points[p]));
    }
  }
  if (out.points.empty() && !waypoints.empty())
    out.points.push_back({waypoints.front(), std::vector<double>(waypoints.front().size()), 0.0});
  return out;
}

MotionPlanningResult planJointMotionAround(ArmKinematicsInterface& k, CollisionInterface& c,
                                           MotionPlanningInterface& planner,
                                           const std::vector<double>& q, const JointGoal& goal,
                                           double dt, manipulation_msgs::JointTrajectory& out,
                                           JointPath& path, const Logger* log) {
  if (Status bad = chainMismatch(k, c); !bad)
    return failure(MotionPlanningStatus::InvalidInput, bad.prefixed("collision check").message());
  MotionPlanningResult r = goal.isPose
                               ? planJointPathToPose(k, c, planner, q, goal.pose, path)
                               : planJointPath(c, planner, k.limits(), q, goal.joints, path);
  if (!r.ok()) return r;
  manipulation_msgs::JointTrajectory t;
  // Timed and checked as the driver checks a received trajectory, here before it is sent.
  if (Status why = timeJointPathAround(k, c, path.waypoints, dt, t, path.timing, log); !why) {
    MotionPlanningResult refused =
        failure(MotionPlanningStatus::NoPathFound, "the timed path is refused: " + why.message());
    refused.report = path.report;
    return refused;
  }
  out = std::move(t);
  r.report = path.report;
  return r;
}

}  // namespace star::planning
