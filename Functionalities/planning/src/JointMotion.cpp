#include "star/planning/JointMotion.hpp"

#include <algorithm>
#include <cmath>

#include "star/trajectory/RestToRestProfile.hpp"
#include "star/trajectory/SegmentLimits.hpp"

namespace star::planning {

using trajectory::AxisLimits;
using trajectory::RestToRestProfile;

manipulation_msgs::JointTrajectory jointSpaceTrajectory(const std::vector<double>& q0,
                                                        const std::vector<double>& q1,
                                                        const JointLimits& limits,
                                                        double limitMargin, double dt) {
  // Along the joint-space segment, s in [0, 1]: joint j moves s * d_j, so the segment's speed,
  // acceleration and jerk are bounded by the tightest joint; every joint then starts and ends
  // together, on the segment (phase synchronised), and the segment's time-optimal profile is the
  // shortest such motion.
  const AxisLimits s = trajectory::segmentLimits(q0, q1, limits, limitMargin);
  manipulation_msgs::JointTrajectory t;
  if (!std::isfinite(s.velocity)) {  // already there
    t.points.push_back({q0, std::vector<double>(q0.size(), 0.0), 0.0});
    return t;
  }
  // No jerk limit: infinite, which the profile takes for the trapezoid.
  const RestToRestProfile timing(1.0, s);
  const double total = timing.duration();
  // Every dt, and where the jerk changes: between two points the driver samples a cubic (Hermite
  // on their positions and velocities), which is the profile itself only when no jerk change
  // lies between them; across one it would overshoot the acceleration and the jerk.
  std::vector<double> times = timing.jerkChanges();
  const size_t steps = static_cast<size_t>(std::ceil(total / dt));
  for (size_t i = 0; i < steps; ++i) times.push_back(static_cast<double>(i) * dt);
  std::sort(times.begin(), times.end());
  // A jerk change within rounding of a grid time, or of the end, is that point.
  times.erase(
      std::unique(times.begin(), times.end(), [](double a, double b) { return b - a <= 1e-9; }),
      times.end());
  while (!times.empty() && times.back() >= total - 1e-9) times.pop_back();
  times.push_back(total);
  t.points.reserve(times.size());
  for (size_t i = 0; i < times.size(); ++i) {
    const bool last = i + 1 == times.size();
    const double time = times[i];
    const double at = last ? 1.0 : timing.position(time);
    const double speed = last ? 0.0 : timing.speed(time);
    manipulation_msgs::JointTrajectoryPoint p;
    p.time_from_start = time;
    p.positions.resize(q0.size());
    p.velocities.resize(q0.size());
    for (size_t j = 0; j < q0.size(); ++j) {
      p.positions[j] = q0[j] + at * (q1[j] - q0[j]);
      p.velocities[j] = speed * (q1[j] - q0[j]);
    }
    t.points.push_back(std::move(p));
  }
  return t;
}

std::vector<std::vector<double>> jointSolutionsNearestFirst(ArmKinematicsInterface& k,
                                                            const std::vector<double>& q,
                                                            const Transform3D& target,
                                                            std::string& why) {
  std::vector<std::vector<double>> candidates;
  std::vector<double> seeded;
  const KinematicsResult first = k.computeInverseKinematics(target, seeded, q);
  if (first.ok()) candidates.push_back(seeded);
  std::vector<std::vector<double>> all;
  if (k.computeInverseKinematicsAll(target, all).ok())
    for (const auto& s : all) {
      const bool known = std::any_of(candidates.begin(), candidates.end(), [&](const auto& o) {
        for (size_t j = 0; j < o.size(); ++j)
          if (std::fabs(o[j] - s[j]) > 1e-6) return false;
        return true;
      });
      if (!known) candidates.push_back(s);
    }
  if (candidates.empty())
    why = std::string("no joint solution for the target: ") + toString(first.code) + ": " +
          first.message;
  auto distance = [&](const std::vector<double>& s) {
    double d = 0;
    for (size_t j = 0; j < s.size(); ++j) d += (s[j] - q[j]) * (s[j] - q[j]);
    return d;
  };
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](const auto& a, const auto& b) { return distance(a) < distance(b); });
  return candidates;
}

}  // namespace star::planning
