#include "star/trajectory/PathBrake.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace star::trajectory {

namespace {
// Halvings of the family's fraction: the brake found is within 2^-kBisections of the fastest.
constexpr int kBisections = 20;
// Below this a joint's rate along the path counts as still: it bounds nothing.
constexpr double kStill = 1e-9;
// The rate's deceleration and jerk when no joint bounds them (every joint still where the brake
// starts): a brake well inside one period, which the sampled check then judges like any other.
constexpr double kUnbounded = 1e6;
}  // namespace

const char* toString(BrakeStatus s) {
  switch (s) {
    case BrakeStatus::Ok:
      return "ok";
    case BrakeStatus::BadInput:
      return "bad input";
    case BrakeStatus::NoBrake:
      return "no brake";
  }
  return "?";
}

void PathBrake::reserve(size_t joints) {
  for (auto* v : {&q_, &qd_, &qdd_, &previous_}) v->assign(joints, 0.0);
}

BrakeResult PathBrake::plan(const manipulation_msgs::JointTrajectory& trajectory, double from,
                            const std::vector<double>& lastAcceleration, const JointLimits& limits,
                            double scale, double period) {
  if (trajectory.points.empty()) return {BrakeStatus::BadInput, "the trajectory has no point"};
  const size_t n = trajectory.points.front().positions.size();
  if (!(period > 0) || !std::isfinite(period) || !(scale > 0) || !std::isfinite(scale))
    return {BrakeStatus::BadInput, "the period and the limits' scale must be > 0 and finite"};
  if (limits.maxVelocity.size() != n || limits.maxAcceleration.size() != n ||
      (!limits.maxJerk.empty() && limits.maxJerk.size() != n) || lastAcceleration.size() != n)
    return {BrakeStatus::BadInput, "limits or accelerations of another size than the joints"};
  reserve(n);
  from_ = std::isfinite(from) ? std::max(from, 0.0) : 0.0;
  trajectoryEnd_ = trajectory.duration();
  // Where the brake starts, Q' bounds the rate's change: q'' gets Q' dr, q''' gets Q' d2r.
  sampler_.restart();
  sampler_.sample(trajectory, from_, q_, qd_, qdd_);
  full_ = {1.0, kUnbounded, kUnbounded};
  for (size_t j = 0; j < n; ++j) {
    const double rate = std::fabs(qd_[j]);
    if (rate < kStill) continue;
    full_.acceleration = std::min(full_.acceleration, scale * limits.maxAcceleration[j] / rate);
    if (!limits.maxJerk.empty())
      full_.jerk = std::min(full_.jerk, scale * limits.maxJerk[j] / rate);
  }
  double feasible = 1, infeasible = 1;
  if (!makeRate(1.0) || !withinLimits(trajectory, lastAcceleration, limits, scale, period))
    feasible = 0;
  for (int i = 0; feasible < infeasible && i < kBisections; ++i) {
    const double mid = 0.5 * (feasible + infeasible);
    if (makeRate(mid) && withinLimits(trajectory, lastAcceleration, limits, scale, period))
      feasible = mid;
    else
      infeasible = mid;
  }
  if (feasible == 0 || !makeRate(feasible))
    return {BrakeStatus::NoBrake, "no brake along the path keeps within the limits"};
  sampler_.restart();  // for the caller's sample() calls, from the brake's start
  return {};
}

// The rate's stop at `fraction` of full_; duration_ up to where the arm is at rest: the rate's
// end, or the trajectory's if the path runs out first.
bool PathBrake::makeRate(double fraction) {
  const AxisLimits l{1.0, fraction * full_.acceleration, fraction * full_.jerk};
  if (!JerkLimitedProfile::stopFrom(1.0, 0.0, l, rate_).ok()) return false;
  duration_ = rate_.duration();
  const double left = trajectoryEnd_ - from_;
  if (rate_.finalPosition() <= left) return true;
  // The trajectory time covered never decreases with brake time: bisect for where it is `left`.
  double lo = 0, hi = duration_;
  for (int i = 0; i < 60 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (rate_.at(mid).position < left ? lo : hi) = mid;
  }
  duration_ = hi;
  return true;
}

// The brake sampled as a driver sends it: every period from the last setpoint, the last sample
// at the end, and the step to rest after it.
bool PathBrake::withinLimits(const manipulation_msgs::JointTrajectory& trajectory,
                             const std::vector<double>& lastAcceleration, const JointLimits& limits,
                             double scale, double period) {
  const size_t n = q_.size();
  const bool jerkLimited = !limits.maxJerk.empty();
  std::copy(lastAcceleration.begin(), lastAcceleration.end(), previous_.begin());
  sampler_.restart();
  auto within = [&](size_t j, double velocity, double acceleration) {
    const double jerk = std::fabs(acceleration - previous_[j]) / period;
    return std::fabs(velocity) <= scale * limits.maxVelocity[j] &&
           std::fabs(acceleration) <= scale * limits.maxAcceleration[j] &&
           (!jerkLimited || jerk <= scale * limits.maxJerk[j]);
  };
  for (double t = period;; t += period) {
    const double at = std::min(t, duration_);
    sample(trajectory, at, q_, qd_, qdd_);
    for (size_t j = 0; j < n; ++j) {
      if (!within(j, qd_[j], qdd_[j])) return false;
      previous_[j] = qdd_[j];
    }
    if (at >= duration_) break;
  }
  for (size_t j = 0; j < n; ++j)
    if (!within(j, 0.0, 0.0)) return false;
  return true;
}

void PathBrake::sample(const manipulation_msgs::JointTrajectory& trajectory, double t,
                       std::vector<double>& positions, std::vector<double>& velocities,
                       std::vector<double>& accelerations) {
  const AxisState r = rate_.at(std::clamp(t, 0.0, duration_));
  const double tau = std::min(from_ + r.position, trajectoryEnd_);
  sampler_.sample(trajectory, tau, positions, velocities, accelerations);
  const bool atRest = t >= duration_;
  for (size_t j = 0; j < positions.size(); ++j) {
    accelerations[j] =
        atRest ? 0.0 : accelerations[j] * r.velocity * r.velocity + velocities[j] * r.acceleration;
    velocities[j] = atRest ? 0.0 : velocities[j] * r.velocity;
  }
}

}  // namespace star::trajectory
