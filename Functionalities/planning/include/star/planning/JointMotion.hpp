#pragma once
// JOINT motions: a move on a straight line in joint space, timed so that every joint stays
// within a fraction of its velocity, acceleration (and jerk) limits, and the goal's joint
// solutions nearest first. JointPath.hpp plans a JOINT motion with them, around obstacles.
#include <string>
#include <vector>

#include "star/ArmKinematicsInterface.hpp"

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

}  // namespace star::planning
