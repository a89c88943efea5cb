#include "star/trajectory/PathBrake.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "star/trajectory/SegmentLimits.hpp"

namespace star::trajectory {

namespace {
// The rate's deceleration A (1/s^2) is searched by bisection of its logarithm, within 2^-20 of
// its range, for each ratio A / J (s) of the rate's deceleration to its jerk: a stop where the
// trajectory already brakes hard wants a gentle, long ramp of the rate (large ratios), one right
// after a start, where the joints barely move but accelerate, a quick drop (small ratios).
constexpr int kBisections = 20;
constexpr std::array<double, 6> kRatios = {0.3, 0.1, 0.03, 0.01, 0.003, 0.001};
constexpr double kMostDeceleration = 1e4;  // 1/s^2: the rate falls to 0 in about 10 ms
constexpr double kInfinite = std::numeric_limits<double>::infinity();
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
  for (auto* v : {&q_, &qd_, &qdd_, &previous_, &previousVelocity_}) v->assign(joints, 0.0);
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
  if (planOnSegment(trajectory, lastAcceleration, limits, scale) &&
      withinLimits(trajectory, lastAcceleration, limits, scale, period)) {
    sampler_.restart();
    return {};
  }
  onSegment_ = false;
  auto feasible = [&](double deceleration, double ratio) {
    return makeRate(deceleration, ratio) &&
           withinLimits(trajectory, lastAcceleration, limits, scale, period);
  };
  // Curved paths (lines): the candidates are running out (the trajectory's own end), and per ratio
  // the hardest feasible brake; the shortest wins. A brake slower than running out is no candidate,
  // which bounds the search from below.
  double best = feasible(0.0, 0.0) ? duration_ : kInfinite;
  double bestDeceleration = 0, bestRatio = 0;
  const double left = trajectoryEnd_ - from_;
  const double gentlest = std::log(std::max(1.0 / std::max(left, period), 1e-3));
  for (double ratio : kRatios) {
    double lo = gentlest, hi = std::log(kMostDeceleration);
    if (!feasible(std::exp(lo), ratio)) continue;
    if (feasible(std::exp(hi), ratio)) lo = hi;
    for (int i = 0; i < kBisections && hi - lo > 1e-6; ++i) {
      const double mid = 0.5 * (lo + hi);
      (feasible(std::exp(mid), ratio) ? lo : hi) = mid;
    }
    if (makeRate(std::exp(lo), ratio) && duration_ < best) {
      best = duration_;
      bestDeceleration = std::exp(lo);
      bestRatio = ratio;
    }
  }
  if (best == kInfinite)
    return {BrakeStatus::NoBrake, "no brake along the path keeps within the limits"};
  makeRate(bestDeceleration, bestRatio);
  sampler_.restart();  // for the caller's sample() calls, from the brake's start
  return {};
}

// A trajectory on one straight joint-space segment (a JOINT motion: every point on the line
// from the first to the last) brakes as its segment parameter's own jerk-limited stop, within the
// tightest joint's limits over its share of the segment: the fastest stop on it there is.
bool PathBrake::planOnSegment(const manipulation_msgs::JointTrajectory& trajectory,
                              const std::vector<double>& lastAcceleration,
                              const JointLimits& limits, double scale) {
  const auto& first = trajectory.points.front().positions;
  const auto& last = trajectory.points.back().positions;
  const size_t n = first.size();
  size_t far = 0;
  for (size_t j = 1; j < n; ++j)
    if (std::fabs(last[j] - first[j]) > std::fabs(last[far] - first[far])) far = j;
  const double d = last[far] - first[far];
  if (std::fabs(d) < 1e-9 || limits.maxJerk.empty()) return false;
  for (const auto& p : trajectory.points) {
    const double f = (p.positions[far] - first[far]) / d;
    for (size_t j = 0; j < n; ++j)
      if (std::fabs(p.positions[j] - first[j] - f * (last[j] - first[j])) > 1e-9) return false;
  }
  // A hair inside `scale`, so that the sampled check's rounding cannot refuse the limits' edge.
  scale *= 1 - 1e-9;
  // The segment parameter's limits, in the far joint's units (it moves |d| over the segment).
  AxisLimits path = segmentLimits(first, last, limits, scale);
  path.velocity *= std::fabs(d), path.acceleration *= std::fabs(d), path.jerk *= std::fabs(d);
  // In the far joint's units along the segment (its position, rate and acceleration).
  sampler_.restart();
  sampler_.sample(trajectory, from_, q_, qd_, qdd_);
  segmentFrom_ = q_[far];
  segmentUnit_ = far;
  const double acceleration =
      std::clamp(lastAcceleration[far], -path.acceleration, path.acceleration);
  onSegment_ = JerkLimitedProfile::stopFrom(qd_[far], acceleration, path, rate_).ok();
  if (onSegment_) duration_ = rate_.duration();
  return onSegment_;
}

// The rate's stop with `deceleration` and deceleration / ratio as its jerk (deceleration 0: no
// brake, the trajectory runs out at rate 1); duration_ up to where the arm is at rest: the rate's
// end, or the trajectory's if the path runs out first.
bool PathBrake::makeRate(double deceleration, double ratio) {
  const double left = trajectoryEnd_ - from_;
  runOut_ = deceleration == 0.0;
  if (runOut_ || left <= 0) {
    duration_ = std::max(left, 0.0);
    return true;
  }
  const AxisLimits l{1.0, deceleration, deceleration / ratio};
  if (!JerkLimitedProfile::stopFrom(1.0, 0.0, l, rate_).ok()) return false;
  duration_ = rate_.duration();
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

// The brake sampled four times a period from the last setpoint, the last sample at the end,
// and the step to rest after it: a driver's setpoints fall anywhere on it (a cycle that comes
// early samples it early), and its jerk (the change of acceleration between two setpoints over
// the period) is at most the largest jerk between samples this close.
bool PathBrake::withinLimits(const manipulation_msgs::JointTrajectory& trajectory,
                             const std::vector<double>& lastAcceleration, const JointLimits& limits,
                             double scale, double period) {
  constexpr int kSamplesAPeriod = 4;
  const double step = period / kSamplesAPeriod;
  const size_t n = q_.size();
  const bool jerkLimited = !limits.maxJerk.empty();
  // Where the brake starts: the trajectory's velocity there and the last setpoint's acceleration.
  sampler_.restart();
  sampler_.sample(trajectory, from_, q_, previousVelocity_, qdd_);
  std::copy(lastAcceleration.begin(), lastAcceleration.end(), previous_.begin());
  sampler_.restart();
  // The samples' own accelerations, and the one their velocities imply (a brake that is at rest
  // within one sample would otherwise stop the arm in no time with no acceleration on record).
  auto within = [&](size_t j, double velocity, double acceleration) {
    const double jerk = std::fabs(acceleration - previous_[j]) / step;
    const double implied = std::fabs(velocity - previousVelocity_[j]) / step;
    const double maxAcceleration = scale * limits.maxAcceleration[j];
    return std::fabs(velocity) <= scale * limits.maxVelocity[j] &&
           std::fabs(acceleration) <= maxAcceleration && implied <= maxAcceleration * 1.001 &&
           (!jerkLimited || jerk <= scale * limits.maxJerk[j]);
  };
  for (int k = 1;; ++k) {
    const double at = std::min(k * step, duration_);
    sample(trajectory, at, q_, qd_, qdd_);
    for (size_t j = 0; j < n; ++j) {
      if (!within(j, qd_[j], qdd_[j])) return false;
      previous_[j] = qdd_[j];
      previousVelocity_[j] = qd_[j];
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
  const double clamped = std::clamp(t, 0.0, duration_);
  if (onSegment_) return sampleOnSegment(trajectory, clamped, positions, velocities, accelerations);
  const AxisState r = runOut_ ? AxisState{clamped, 1.0, 0.0, 0.0} : rate_.at(clamped);
  const double tau = std::min(from_ + r.position, trajectoryEnd_);
  sampler_.sample(trajectory, tau, positions, velocities, accelerations);
  const bool atRest = t >= duration_;
  for (size_t j = 0; j < positions.size(); ++j) {
    accelerations[j] =
        atRest ? 0.0 : accelerations[j] * r.velocity * r.velocity + velocities[j] * r.acceleration;
    velocities[j] = atRest ? 0.0 : velocities[j] * r.velocity;
  }
}

void PathBrake::sampleOnSegment(const manipulation_msgs::JointTrajectory& trajectory, double t,
                                std::vector<double>& positions, std::vector<double>& velocities,
                                std::vector<double>& accelerations) const {
  const auto& first = trajectory.points.front().positions;
  const auto& last = trajectory.points.back().positions;
  const size_t n = first.size(), far = segmentUnit_;
  positions.resize(n);
  velocities.resize(n);
  accelerations.resize(n);
  const AxisState a = rate_.at(t);
  const double d = last[far] - first[far];
  const double along = std::clamp((segmentFrom_ + a.position - first[far]) / d, 0.0, 1.0);
  const bool atRest = t >= duration_;
  for (size_t j = 0; j < n; ++j) {
    const double share = (last[j] - first[j]) / d;
    positions[j] = first[j] + along * (last[j] - first[j]);
    velocities[j] = atRest ? 0.0 : a.velocity * share;
    accelerations[j] = atRest ? 0.0 : a.acceleration * share;
  }
}

}  // namespace star::trajectory
