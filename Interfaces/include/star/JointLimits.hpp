#pragma once
// A serial arm's joint limits and the one check of joint values against them, shared by the
// planner, the driver and the arms (each used to write its own, with its own message).
#include <cstddef>
#include <string>
#include <vector>

#include "star/Status.hpp"

namespace star {

struct JointLimits {
  std::vector<double> lower, upper;     // rad
  std::vector<double> maxVelocity;      // rad/s
  std::vector<double> maxAcceleration;  // rad/s^2
  // rad/s^3; empty: no jerk limit is known, and JOINT motions are timed with the trapezoid (an
  // acceleration that steps at each corner) instead of the jerk-limited profile.
  std::vector<double> maxJerk;

  // Joint j's value q is within [lower - slack, upper + slack] (NaN is not).
  bool contains(size_t j, double q, double slack = 0) const {
    return q >= lower[j] - slack && q <= upper[j] + slack;
  }
};

// The first thing wrong with a set of joint positions. Checking never allocates (the driver
// checks every setpoint in its periodic task); only describing a failure does.
struct JointLimitCheck {
  enum class Code { Ok, WrongSize, NotFinite, OutsideLimits };
  Code code = Code::Ok;
  size_t joint = 0;   // 0-based index of the offending joint (OutsideLimits, NotFinite)
  double value = 0;   // its value, rad
  size_t size = 0;    // how many values were given (WrongSize)
  size_t joints = 0;  // how many the arm has (WrongSize)
  bool ok() const { return code == Code::Ok; }
};

// `slack` (rad) widens every limit: a value a solver left a rounding error outside still passes.
JointLimitCheck checkJointLimits(const JointLimits& limits, const std::vector<double>& positions,
                                 double slack = 0);

// Only the right size (`joints`) and finite, whatever the limits: for values no limit bounds (a
// seed, which is then clamped into the limits; the joints of an FK call, defined everywhere; a
// configuration to check for collisions; velocities). Never OutsideLimits; never allocates.
JointLimitCheck checkJointValues(const std::vector<double>& values, size_t joints);

// "joint 3 = 3.1 rad is outside its limits [-2.959, 2.959]", "joint 2 is not finite (nan)",
// "5 joint values for a 6-joint arm"; empty for Ok.
std::string describe(const JointLimitCheck& check, const JointLimits& limits);
// The same without the limits' values, for a check that had none (checkJointValues).
std::string describe(const JointLimitCheck& check);

// The checks and their description in one, for callers off the periodic path (FK and IK calls,
// a trajectory's start, a command line): "seed: joint 2 is not finite (nan)", "fk: 5 joint values
// for a 6-joint arm".
Status checkJointLimits(const JointLimits& limits, const std::vector<double>& positions,
                        const char* what, double slack = 0);
Status checkJointValues(const std::vector<double>& values, size_t joints, const char* what);

}  // namespace star
