#pragma once
// The limits of a straight joint-space segment's parameter: every joint starts and ends
// together on the segment (phase synchronised), so one axis, the parameter, carries the motion,
// and the tightest joint bounds it.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "star/JointLimits.hpp"
#include "star/trajectory/JerkLimitedProfile.hpp"

namespace star::trajectory {

// For s in [0, 1], joint j at first_j + s (last_j - first_j): each of the parameter's velocity,
// acceleration and jerk limits is the smallest over the joints of the joint's limit times
// `scale`, over the distance the joint moves. A joint that moves less than 1e-12 rad binds
// nothing; where none moves, or `limits` has no jerk limits, a limit is infinite (the
// rest-to-rest profile takes an infinite jerk for the trapezoid). No allocation: the driver's
// brake computes it in its periodic task.
inline AxisLimits segmentLimits(const std::vector<double>& first, const std::vector<double>& last,
                                const JointLimits& limits, double scale = 1.0) {
  AxisLimits s{INFINITY, INFINITY, INFINITY};
  const bool jerkLimited = limits.maxJerk.size() == first.size();
  for (size_t j = 0; j < first.size(); ++j) {
    const double d = std::fabs(last[j] - first[j]);
    if (d < 1e-12) continue;
    s.velocity = std::min(s.velocity, scale * limits.maxVelocity[j] / d);
    s.acceleration = std::min(s.acceleration, scale * limits.maxAcceleration[j] / d);
    if (jerkLimited) s.jerk = std::min(s.jerk, scale * limits.maxJerk[j] / d);
  }
  return s;
}

}  // namespace star::trajectory
