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
};

// The first thing wrong with a set of joint positions. Checking never allocates (the driver
// checks every setpoint in its periodic task); only describing a failure does.
struct JointLimitCheck {
  enum class Code { Ok, WrongSize, NotFinite, OutsideLimits };
  Code code = Code::Ok;
  size_t joint = 0;  // 0-based index of the offending joint (OutsideLimits, NotFinite)
  double value = 0;  // its value, rad
  size_t size = 0;   // how many values were given (WrongSize)
  bool ok() const { return code == Code::Ok; }
};

// `slack` (rad) widens every limit: a value a solver left a rounding error outside still passes.
JointLimitCheck checkJointLimits(const JointLimits& limits, const std::vector<double>& positions,
                                 double slack = 0);

// "joint 3 = 3.1 rad is outside its limits [-2.959, 2.959]", "joint 2 is not finite (nan)",
// "5 joint values for a 6-joint arm"; empty for Ok.
std::string describe(const JointLimitCheck& check, const JointLimits& limits);

// The check and its description in one, for callers off the periodic path (FK and IK calls, a
// trajectory's start): "seed: joint 2 is not finite (nan)".
Status checkJointLimits(const JointLimits& limits, const std::vector<double>& positions,
                        const char* what, double slack = 0);

}  // namespace star
