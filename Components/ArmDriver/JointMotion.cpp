#include "JointMotion.hpp"

#include <algorithm>
#include <cmath>

#include "star/TrapezoidProfile.hpp"

namespace star::arm_driver {

manipulation_msgs::JointTrajectory jointSpaceTrajectory(const std::vector<double>& q0,
                                                        const std::vector<double>& q1,
                                                        const JointLimits& limits,
                                                        double limitMargin, double dt) {
  // Along the joint-space segment, s in [0, 1]: joint j moves s * d_j, so the path speed and
  // acceleration are bounded by the tightest joint.
  double vs = INFINITY, as = INFINITY;
  for (size_t j = 0; j < q0.size(); ++j) {
    const double d = std::fabs(q1[j] - q0[j]);
    if (d < 1e-12) continue;
    vs = std::min(vs, limitMargin * limits.maxVelocity[j] / d);
    as = std::min(as, limitMargin * limits.maxAcceleration[j] / d);
  }
  manipulation_msgs::JointTrajectory t;
  if (!std::isfinite(vs)) {  // already there
    t.points.push_back({q0, std::vector<double>(q0.size(), 0.0), 0.0});
    return t;
  }
  const TrapezoidProfile profile(1.0, vs, as);
  const double total = profile.duration();
  const size_t steps = static_cast<size_t>(std::ceil(total / dt));
  t.points.reserve(steps + 1);
  for (size_t i = 0; i <= steps; ++i) {
    const bool last = i == steps;
    const double time = last ? total : static_cast<double>(i) * dt;
    const double s = last ? 1.0 : profile.position(time);
    const double sd = last ? 0.0 : profile.speed(time);
    manipulation_msgs::JointTrajectoryPoint p;
    p.time_from_start = time;
    p.positions.resize(q0.size());
    p.velocities.resize(q0.size());
    for (size_t j = 0; j < q0.size(); ++j) {
      p.positions[j] = q0[j] + s * (q1[j] - q0[j]);
      p.velocities[j] = sd * (q1[j] - q0[j]);
    }
    t.points.push_back(std::move(p));
  }
  return t;
}

void scaleTime(manipulation_msgs::JointTrajectory& trajectory, double scale) {
  for (auto& p : trajectory.points) {
    p.time_from_start /= scale;
    for (double& v : p.velocities) v *= scale;
  }
}

}  // namespace star::arm_driver
