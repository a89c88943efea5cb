#pragma once
// A joint-space move from q0 to q1 on a straight line in joint space, timed by the trapezoid
// profile so that every joint stays within a fraction of its velocity and acceleration limits.
#include <vector>

#include "star/ArmKinematicsInterface.hpp"

namespace star::arm_driver {

// Points every `dt` seconds (and at the end); the first is q0, at rest, the last q1, at rest.
// limitMargin in (0, 1]: the fraction of the velocity and acceleration limits the move may use.
manipulation_msgs::JointTrajectory jointSpaceTrajectory(const std::vector<double>& q0,
                                                        const std::vector<double>& q1,
                                                        const JointLimits& limits,
                                                        double limitMargin, double dt);

// Stretches a trajectory in time by 1/scale (scale in (0, 1]): slower, same path.
void scaleTime(manipulation_msgs::JointTrajectory& trajectory, double scale);

}  // namespace star::arm_driver
