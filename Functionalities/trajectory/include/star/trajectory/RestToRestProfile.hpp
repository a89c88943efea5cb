#pragma once
// A rest-to-rest motion over a distance, as the planners time a path with it: jerk-limited (the
// time-optimal double S) when a jerk limit is given, else the trapezoid. One face for both, so
// that a planner times its path the same way whichever it gets.
#include <cmath>
#include <cstddef>

#include "star/trajectory/JerkLimitedProfile.hpp"
#include "star/trajectory/TrapezoidProfile.hpp"

namespace star::trajectory {

class RestToRestProfile {
 public:
  // limits.jerk not finite or <= 0: no jerk limit, the trapezoid. Velocity and acceleration
  // limits > 0, distance >= 0 (as TrapezoidProfile takes them).
  RestToRestProfile(double distance, const AxisLimits& limits)
      : trapezoid_(distance, limits.velocity, limits.acceleration) {
    jerkLimited_ = std::isfinite(limits.jerk) && limits.jerk > 0 &&
                   JerkLimitedProfile::restToRest(distance, limits, jerk_).ok();
  }
  bool jerkLimited() const { return jerkLimited_; }
  double duration() const { return jerkLimited_ ? jerk_.duration() : trapezoid_.duration(); }
  // At time t, clamped to [0, duration()].
  double position(double t) const {
    return jerkLimited_ ? jerk_.at(t).position : trapezoid_.position(t);
  }
  double speed(double t) const { return jerkLimited_ ? jerk_.at(t).velocity : trapezoid_.speed(t); }
  // When position() reaches s.
  double timeAt(double s) const { return jerkLimited_ ? jerk_.timeAt(s) : trapezoid_.timeAt(s); }
  // timeAt() of n ascending positions (a path's waypoints) into times.
  void timesAt(const double* s, size_t n, double* times) const {
    if (jerkLimited_) return jerk_.timesAt(s, n, times);
    for (size_t i = 0; i < n; ++i) times[i] = trapezoid_.timeAt(s[i]);
  }

 private:
  TrapezoidProfile trapezoid_;
  JerkLimitedProfile jerk_;
  bool jerkLimited_ = false;
};

}  // namespace star::trajectory
