#include "star/trajectory/Sampling.hpp"

#include <algorithm>

namespace star::trajectory {

void TrajectorySampler::sample(const manipulation_msgs::JointTrajectory& trajectory, double time,
                               std::vector<double>& positions, std::vector<double>& velocities) {
  sampleInto(trajectory, time, positions, velocities, nullptr);
}

void TrajectorySampler::sample(const manipulation_msgs::JointTrajectory& trajectory, double time,
                               std::vector<double>& positions, std::vector<double>& velocities,
                               std::vector<double>& accelerations) {
  sampleInto(trajectory, time, positions, velocities, &accelerations);
}

void TrajectorySampler::sampleInto(const manipulation_msgs::JointTrajectory& trajectory,
                                   double time, std::vector<double>& positions,
                                   std::vector<double>& velocities,
                                   std::vector<double>* accelerations) {
  const auto& pts = trajectory.points;
  while (segment_ + 1 < pts.size() && pts[segment_ + 1].time_from_start <= time) ++segment_;
  const size_t n = pts[segment_].positions.size();
  positions.resize(n);
  velocities.resize(n);
  if (accelerations) accelerations->resize(n);
  if (segment_ + 1 >= pts.size()) {
    positions = pts.back().positions;
    std::fill(velocities.begin(), velocities.end(), 0.0);
    if (accelerations) std::fill(accelerations->begin(), accelerations->end(), 0.0);
    return;
  }
  const auto& a = pts[segment_];
  const auto& b = pts[segment_ + 1];
  const double span = b.time_from_start - a.time_from_start;
  const double s = std::clamp((time - a.time_from_start) / span, 0.0, 1.0);
  for (size_t j = 0; j < n; ++j) {
    const JointSample q =
        hermite(a.positions[j], a.velocities[j], b.positions[j], b.velocities[j], span, s);
    positions[j] = q.position;
    velocities[j] = q.velocity;
    if (accelerations) (*accelerations)[j] = q.acceleration;
  }
}

void scaleTime(manipulation_msgs::JointTrajectory& trajectory, double scale) {
  for (auto& p : trajectory.points) {
    p.time_from_start /= scale;
    for (double& v : p.velocities) v *= scale;
  }
}

}  // namespace star::trajectory
