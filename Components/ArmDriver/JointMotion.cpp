#include "JointMotion.hpp"

#include <algorithm>
#include <cmath>

namespace star::arm_driver {

manipulation_msgs::JointTrajectory jointSpaceTrajectory(const std::vector<double>& q0,
                                                        const std::vector<double>& q1,
                                                        const JointLimits& limits,
                                                        double speedScale, double dt) {
  // Along the joint-space segment, s in [0, 1]: joint j moves s * d_j, so the path speed and
  // acceleration are bounded by the tightest joint.
  double vs = INFINITY, as = INFINITY;
  for (size_t j = 0; j < q0.size(); ++j) {
    const double d = std::fabs(q1[j] - q0[j]);
    if (d < 1e-12) continue;
    vs = std::min(vs, speedScale * limits.maxVelocity[j] / d);
    as = std::min(as, speedScale * speedScale * limits.maxAcceleration[j] / d);
  }
  manipulation_msgs::JointTrajectory t;
  if (!std::isfinite(vs)) {  // already there
    t.points.push_back({q0, std::vector<double>(q0.size(), 0.0), 0.0});
    return t;
  }
  // Trapezoid, or triangle when the top speed is never reached.
  double ta = vs / as, tc = 0;
  if (vs * ta >= 1.0) {
    ta = std::sqrt(1.0 / as);
    vs = as * ta;
  } else {
    tc = (1.0 - vs * ta) / vs;
  }
  const double total = 2 * ta + tc;
  auto sample = [&](double time, double& s, double& sd) {
    if (time < ta) {
      s = 0.5 * as * time * time, sd = as * time;
    } else if (time < ta + tc) {
      s = 0.5 * vs * ta + vs * (time - ta), sd = vs;
    } else {
      const double r = std::max(0.0, total - time);
      s = 1.0 - 0.5 * as * r * r, sd = as * r;
    }
  };
  const size_t steps = static_cast<size_t>(std::ceil(total / dt));
  for (size_t i = 0; i <= steps; ++i) {
    const double time = i == steps ? total : static_cast<double>(i) * dt;
    double s = 0, sd = 0;
    sample(time, s, sd);
    if (i == steps) s = 1.0, sd = 0.0;
    manipulation_msgs::JointTrajectoryPoint p;
    p.time_from_start = time;
    for (size_t j = 0; j < q0.size(); ++j) {
      p.positions.push_back(q0[j] + s * (q1[j] - q0[j]));
      p.velocities.push_back(sd * (q1[j] - q0[j]));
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
