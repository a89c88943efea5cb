#pragma once
// A time-optimal, jerk-limited motion of one axis (the "double S": up to seven segments of
// constant jerk +J, 0, -J, 0, -J, 0, +J), in closed form:
// - restToRest: from rest over a distance to rest, as fast as the velocity, acceleration and
//   jerk limits allow (the velocity or the acceleration limit may not be reached on a short move);
// - stopFrom: from any velocity and acceleration (within the acceleration limit) to rest, as fast
//   as the acceleration and jerk limits allow, wherever that ends (a controlled stop).
// Where the trapezoid steps its acceleration at every corner (unbounded jerk: what shakes an
// arm's gearboxes when a motion starts or stops), this one ramps it. Units are the caller's
// (m or rad, s). Value types in and out; every refusal is a named ProfileStatus with a message.
#include <array>
#include <cstddef>
#include <string>

namespace star::trajectory {

struct AxisLimits {
  double velocity = 0;      // > 0, finite
  double acceleration = 0;  // > 0, finite
  double jerk = 0;          // > 0, finite
};

// An axis at one instant.
struct AxisState {
  double position = 0, velocity = 0, acceleration = 0, jerk = 0;
};

enum class ProfileStatus {
  Ok,
  NotFinite,               // a distance, state or limit is NaN or infinite
  LimitNotPositive,        // a limit is <= 0
  NegativeDistance,        // restToRest takes a distance >= 0 (mirror a move the other way)
  AccelerationBeyondLimit  // stopFrom's acceleration is beyond the acceleration limit
};
const char* toString(ProfileStatus s);

struct ProfileResult {
  ProfileStatus status = ProfileStatus::Ok;
  std::string message;  // empty when ok; else what and which value
  bool ok() const { return status == ProfileStatus::Ok; }
};

class JerkLimitedProfile {
 public:
  // From rest at 0 to rest at `distance`; `out` is left as it was on a refusal.
  static ProfileResult restToRest(double distance, const AxisLimits& limits,
                                  JerkLimitedProfile& out);
  // From (velocity, acceleration) at 0 to rest. The velocity may be of either sign; it need not be
  // within the velocity limit (a stop only brakes), the acceleration must be within its limit.
  static ProfileResult stopFrom(double velocity, double acceleration, const AxisLimits& limits,
                                JerkLimitedProfile& out);

  double duration() const { return end_; }
  // Where it ends (restToRest: the distance, exactly).
  double finalPosition() const { return finish_.position; }
  // The state at time t, clamped to [0, duration()]: after the end, at rest at the end.
  AxisState at(double t) const;
  // For a restToRest profile (position never decreases): the time at which it reaches s, s
  // clamped to [0, distance]. A few Newton steps inside the one segment that holds s.
  double timeAt(double s) const;
  // timeAt() of n ascending positions into times: each search starts from the last one's segment
  // and time, so a planner's waypoints cost a step or two of Newton each.
  void timesAt(const double* s, size_t n, double* times) const;
  // The segments' durations (s), in order: jerk up, hold, jerk down, cruise, and the same braking.
  const std::array<double, 7>& segmentDurations() const { return durations_; }

 private:
  void build(const std::array<double, 7>& durations, const std::array<double, 7>& jerks,
             const AxisState& start);
  std::array<double, 7> durations_{}, jerks_{};
  std::array<AxisState, 8> starts_{};  // at each segment's start; [7]: the end
  std::array<double, 8> times_{};      // each segment's start time; [7]: the end
  AxisState finish_;
  double end_ = 0;
};

}  // namespace star::trajectory
