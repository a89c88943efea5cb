#include "star/trajectory/TrapezoidProfile.hpp"

#include <algorithm>
#include <cmath>

namespace star::trajectory {

TrapezoidProfile::TrapezoidProfile(double distance, double maxSpeed, double maxAcceleration)
    : distance_(std::max(0.0, distance)), acceleration_(maxAcceleration) {
  if (!(distance_ > 0)) return;
  rampTime_ = maxSpeed / maxAcceleration;
  rampDistance_ = 0.5 * maxSpeed * rampTime_;
  if (2 * rampDistance_ >= distance_) {  // a triangle: braking starts before the top speed
    rampTime_ = std::sqrt(distance_ / maxAcceleration);
    rampDistance_ = 0.5 * distance_;
    peakSpeed_ = maxAcceleration * rampTime_;
  } else {
    peakSpeed_ = maxSpeed;
    cruiseTime_ = (distance_ - 2 * rampDistance_) / maxSpeed;
  }
  duration_ = 2 * rampTime_ + cruiseTime_;
}

double TrapezoidProfile::position(double t) const {
  t = std::clamp(t, 0.0, duration_);
  if (t < rampTime_) return 0.5 * acceleration_ * t * t;
  if (t < rampTime_ + cruiseTime_) return rampDistance_ + peakSpeed_ * (t - rampTime_);
  const double left = duration_ - t;
  return distance_ - 0.5 * acceleration_ * left * left;
}

double TrapezoidProfile::speed(double t) const {
  t = std::clamp(t, 0.0, duration_);
  if (t < rampTime_) return acceleration_ * t;
  if (t < rampTime_ + cruiseTime_) return peakSpeed_;
  return acceleration_ * (duration_ - t);
}

double TrapezoidProfile::timeAt(double s) const {
  s = std::clamp(s, 0.0, distance_);
  if (s < rampDistance_) return std::sqrt(2 * s / acceleration_);
  if (s <= distance_ - rampDistance_ && peakSpeed_ > 0)
    return rampTime_ + (s - rampDistance_) / peakSpeed_;
  return duration_ - std::sqrt(2 * (distance_ - s) / acceleration_);
}

}  // namespace star::trajectory
