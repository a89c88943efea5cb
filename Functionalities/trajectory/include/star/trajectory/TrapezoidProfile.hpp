#pragma once
// A rest-to-rest motion over a distance with bounded speed and acceleration: accelerate at the
// bound, cruise at the top speed, brake at the bound; a triangle (no cruise) when the distance
// is too short to reach the top speed. The one trapezoid of the project: the line planner times
// a path with it, the joint planner a joint-space move. Units are the caller's (m or rad, s).
namespace star::trajectory {

class TrapezoidProfile {
 public:
  // distance >= 0; maxSpeed and maxAcceleration > 0 (a zero distance takes no time).
  TrapezoidProfile(double distance, double maxSpeed, double maxAcceleration);

  double distance() const { return distance_; }
  double duration() const { return duration_; }
  // The speed reached: maxSpeed, or less on a triangle.
  double peakSpeed() const { return peakSpeed_; }

  // At time t, clamped to [0, duration()]: how far along, and how fast.
  double position(double t) const;
  double speed(double t) const;
  // The time at which position() reaches s, s clamped to [0, distance()]: the exact inverse of
  // position(), in closed form (a square root in the ramps, a division in the cruise).
  double timeAt(double s) const;

 private:
  double distance_, acceleration_;
  double peakSpeed_ = 0, rampTime_ = 0, cruiseTime_ = 0, duration_ = 0;
  double rampDistance_ = 0;  // covered by each ramp
};

}  // namespace star::trajectory
