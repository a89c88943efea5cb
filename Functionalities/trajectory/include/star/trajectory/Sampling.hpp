#pragma once
// Where a joint trajectory is at a given time: between two of its points, the cubic Hermite
// segment through their positions and velocities. One definition for everything that follows a
// trajectory (the driver's setpoints, the simulated arm's drives), so that what the driver sends
// and what the simulated arm does with it cannot drift apart.
#include <cstddef>
#include <vector>

#include "star/manipulation_msgs/JointTrajectory.hpp"

namespace star::trajectory {

struct JointSample {
  double position = 0;
  double velocity = 0;
  double acceleration = 0;
};

// The cubic Hermite segment from (p0, v0) to (p1, v1) over `span` s (> 0), at the fraction s in
// [0, 1] of it. Its position and velocity agree: a straight segment with interpolated
// velocities would ask a drive that tracks both for an acceleration jump at every point, worst
// where points are far apart in time (at the start and end of a motion).
inline JointSample hermite(double p0, double v0, double p1, double v1, double span, double s) {
  const double s2 = s * s, s3 = s2 * s;
  return {(2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * span * v0 + (-2 * s3 + 3 * s2) * p1 +
              (s3 - s2) * span * v1,
          (6 * s2 - 6 * s) / span * p0 + (3 * s2 - 4 * s + 1) * v0 + (-6 * s2 + 6 * s) / span * p1 +
              (3 * s2 - 2 * s) * v1,
          ((12 * s - 6) / span * (p0 - p1) + (6 * s - 4) * v0 + (6 * s - 2) * v1) / span};
}

// The quintic from (p0, v0, a0) to (p1, v1, a1) over `span` s (> 0), at the fraction s in [0, 1]
// of it: what a drive that takes acceleration setpoints as well interpolates between two, so
// that its acceleration is continuous too (a cubic's steps at every setpoint).
inline JointSample quinticHermite(double p0, double v0, double a0, double p1, double v1, double a1,
                                  double span, double s) {
  const double T = span, d = p1 - p0;
  const double c3 = (20 * d - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T * T) / (2 * T * T * T);
  const double c4 =
      (-30 * d + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T * T) / (2 * T * T * T * T);
  const double c5 = (12 * d - 6 * (v1 + v0) * T + (a1 - a0) * T * T) / (2 * T * T * T * T * T);
  const double t = s * T;
  return {p0 + t * (v0 + t * (0.5 * a0 + t * (c3 + t * (c4 + t * c5)))),
          v0 + t * (a0 + t * (3 * c3 + t * (4 * c4 + t * 5 * c5))),
          a0 + t * (6 * c3 + t * (12 * c4 + t * 20 * c5))};
}

// Samples one trajectory at times that do not decrease (a control loop's), finding each time's
// segment from the last one's rather than from the start: constant time per sample, and no
// allocation once the output vectors have the joint count.
class TrajectorySampler {
 public:
  // For a new trajectory: back to its first segment.
  void restart() { segment_ = 0; }
  // Positions and velocities at `time` (s from the start) into the two vectors, resized to the
  // trajectory's joint count; past the last point, the last point at rest. Needs a point.
  void sample(const manipulation_msgs::JointTrajectory& trajectory, double time,
              std::vector<double>& positions, std::vector<double>& velocities);
  // The same with the accelerations (for a plot or a check; the driver sends none).
  void sample(const manipulation_msgs::JointTrajectory& trajectory, double time,
              std::vector<double>& positions, std::vector<double>& velocities,
              std::vector<double>& accelerations);
  // The point at or before the last sampled time (0-based).
  size_t segment() const { return segment_; }

 private:
  void sampleInto(const manipulation_msgs::JointTrajectory& trajectory, double time,
                  std::vector<double>& positions, std::vector<double>& velocities,
                  std::vector<double>* accelerations);
  size_t segment_ = 0;
};

// Stretches a trajectory in time by 1/scale (scale in (0, 1]): slower, the same path.
void scaleTime(manipulation_msgs::JointTrajectory& trajectory, double scale);

}  // namespace star::trajectory
