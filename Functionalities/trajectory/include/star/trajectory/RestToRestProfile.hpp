#pragma once
// A rest-to-rest motion over a distance, as the planners time a path with it: jerk-limited (the
// time-optimal double S) when a jerk limit is given, else the trapezoid. One face for both, so
// that a planner times its path the same way whichever it gets.
#include <cmath>
#include <cstddef>
#include <vector>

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
  // The times at which the jerk changes (the double S's segment boundaries, inside the motion),
  // in order; none for the trapezoid. A cubic between two points on either side of one would
  // round off the corner: a planner puts points there.
  std::vector<double> jerkChanges() const {
    std::vector<double> out;
    if (!jerkLimited_) return out;
    double t = 0;
    for (size_t k = 0; k + 1 < 7; ++k) {
      t += jerk_.segmentDurations()[k];
      if (t > 0 && t < jerk_.duration() && (out.empty() || t > out.back())) out.push_back(t);
    }
    return out;
  }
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
