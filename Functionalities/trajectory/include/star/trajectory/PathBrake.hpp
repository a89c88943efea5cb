#pragma once
// A controlled stop along a running trajectory's own path. The trajectory's time runs on at a
// rate that falls from 1 to 0 along a jerk-limited stop profile (JerkLimitedProfile::stopFrom of
// the rate), so every joint stays on the path it was following (a line stays a line, a checked
// joint-space segment stays that segment) and comes to rest smoothly. At brake time t, with the
// trajectory's time tau(t), rate r = dtau/dt and its change dr = dr/dt:
//   q(t) = Q(tau),  q'(t) = Q'(tau) r,  q''(t) = Q''(tau) r^2 + Q'(tau) dr,
// where Q is the trajectory as TrajectorySampler samples it. The brake is the fastest of a
// family (the rate's stop profiles, by their deceleration, found by bisection, and six ratios of
// deceleration to jerk) whose samples, four a period from where the last setpoint was, keep
// every joint within its velocity, acceleration and jerk limits; a trajectory that would end
// sooner than any such brake simply runs to its end (its own stop). That is not the
// time-optimal stop along a curved path (a time-optimal path parameterisation problem), and
// right after a start, where the joints accelerate but barely move, it is slow. A trajectory on
// one straight joint-space segment (a JOINT motion) brakes instead as the segment parameter's
// own jerk-limited stop, the fastest there is on it. Value types in, a named result out.
#include <cstddef>
#include <vector>

#include "star/JointLimits.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"
#include "star/trajectory/JerkLimitedProfile.hpp"
#include "star/trajectory/Sampling.hpp"

namespace star::trajectory {

enum class BrakeStatus {
  Ok,
  BadInput,  // no point, a period <= 0, limits of the wrong size or not positive
  NoBrake    // no brake of the family keeps within the limits (the last setpoint already not)
};
const char* toString(BrakeStatus s);

struct BrakeResult {
  BrakeStatus status = BrakeStatus::Ok;
  const char* message = "";  // a static string: planning a brake allocates nothing
  bool ok() const { return status == BrakeStatus::Ok; }
};

class PathBrake {
 public:
  // Sizes the scratch for an n-joint arm, so that plan() and sample() allocate nothing.
  void reserve(size_t joints);
  // The brake of `trajectory` from its time `from` (where the last setpoint was, moving at rate
  // 1), the joints' acceleration there being `lastAcceleration`, sampled every `period` s.
  // Velocity, acceleration and jerk stay within `scale` times `limits` wherever the brake is
  // sampled (checked four times a period), so that a driver's setpoints, a period apart or less,
  // change their acceleration by at most the jerk limit times their spacing.
  BrakeResult plan(const manipulation_msgs::JointTrajectory& trajectory, double from,
                   const std::vector<double>& lastAcceleration, const JointLimits& limits,
                   double scale, double period);
  // s from the brake's start until the arm is at rest.
  double duration() const { return duration_; }
  // The joints at brake time t (clamped to [0, duration()]); times must not decrease between
  // two calls after plan() (the trajectory's sampler goes forward).
  void sample(const manipulation_msgs::JointTrajectory& trajectory, double t,
              std::vector<double>& positions, std::vector<double>& velocities,
              std::vector<double>& accelerations);

 private:
  bool withinLimits(const manipulation_msgs::JointTrajectory& trajectory,
                    const std::vector<double>& lastAcceleration, const JointLimits& limits,
                    double scale, double period);
  bool makeRate(double deceleration, double ratio);
  bool planOnSegment(const manipulation_msgs::JointTrajectory& trajectory,
                     const std::vector<double>& lastAcceleration, const JointLimits& limits,
                     double scale);
  void sampleOnSegment(const manipulation_msgs::JointTrajectory& trajectory, double t,
                       std::vector<double>& positions, std::vector<double>& velocities,
                       std::vector<double>& accelerations) const;
  // On a single joint-space segment rate_ is the far joint's own stop, from segmentFrom_.
  bool onSegment_ = false;
  size_t segmentUnit_ = 0;
  double segmentFrom_ = 0;
  JerkLimitedProfile rate_;
  bool runOut_ = false;
  double from_ = 0, duration_ = 0, trajectoryEnd_ = 0;
  TrajectorySampler sampler_;
  std::vector<double> q_, qd_, qdd_, previous_, previousVelocity_;
};

}  // namespace star::trajectory
