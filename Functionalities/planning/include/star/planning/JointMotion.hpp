#pragma once
// JOINT motions: a move on a straight line in joint space, timed by the trapezoid profile so
// that every joint stays within a fraction of its velocity and acceleration limits, and the
// choice of the goal's joint solution that makes such a move clear of collisions.
#include <string>
#include <vector>

#include "star/ArmKinematicsInterface.hpp"
#include "star/CollisionInterface.hpp"
#include "star/Logging.hpp"

namespace star::planning {

// Points every `dt` seconds (and at the end); the first is q0, at rest, the last q1, at rest,
// every joint on the straight joint-space segment between them, in the shortest time the limits
// allow for it: jerk-limited when `limits` has a jerk limit per joint, else a trapezoid.
// limitMargin in (0, 1]: the fraction of the velocity, acceleration and jerk limits the move may
// use.
manipulation_msgs::JointTrajectory jointSpaceTrajectory(const std::vector<double>& q0,
                                                        const std::vector<double>& q1,
                                                        const JointLimits& limits,
                                                        double limitMargin, double dt);

// The in-limit IK solutions of `target`, nearest to q (joint-space distance) first: the one seeded
// from q, then every branch the plugin enumerates. Empty, with `why`, when there is none.
std::vector<std::vector<double>> jointSolutionsNearestFirst(ArmKinematicsInterface& k,
                                                            const std::vector<double>& q,
                                                            const Transform3D& target,
                                                            std::string& why);

// A JOINT motion to `target`: the in-limit IK solutions nearest to q first (the one seeded
// from q, then every branch the plugin enumerates), the first whose joint-space motion is
// clear, timed within k's limitMargin() of its limits. Ok with `out` filled; else why not.
Status planJointMotion(ArmKinematicsInterface& k, CollisionInterface& c,
                       const std::vector<double>& q, const Transform3D& target, double step,
                       manipulation_msgs::JointTrajectory& out, const Logger* log = nullptr);

}  // namespace star::planning
