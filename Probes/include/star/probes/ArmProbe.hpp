#pragma once
// What an arm received from the driver, counted: lets a test check a guard's effect on the arm
// itself (it was stopped, nothing came after) rather than infer it from what the driver says.
// The simulated arm offers it next to ArmInterface; a test reaches it with dynamic_cast from
// the ArmInterface slot's object. A real arm needs none.
#include <cstdint>

namespace star {

struct ArmCallCounts {
  uint64_t reads = 0;               // readJointState calls answered with a state
  uint64_t setpoints = 0;           // sendJointSetpoint calls accepted
  uint64_t refusedSetpoints = 0;    // sendJointSetpoint calls refused
  uint64_t trajectories = 0;        // startTrajectory calls accepted
  uint64_t stops = 0;               // stop calls
  uint64_t setpointsSinceStop = 0;  // setpoint and trajectory calls since the last stop call
};

class ArmProbe {
 public:
  virtual ~ArmProbe();
  // Safe to call from any thread while the arm is in use.
  virtual ArmCallCounts callCounts() const = 0;
};

}  // namespace star
