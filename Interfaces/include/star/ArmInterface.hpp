#pragma once
// The narrow boundary between the driver and an arm (simulated, or the robot's onboard node).
// The driver never knows which one is behind it.
#include <string>
#include <vector>

#include "star/Functionality.hpp"
#include "star/JointLimits.hpp"
#include "star/Status.hpp"
#include "star/manipulation_msgs/JointState.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"

namespace star {

struct ArmDescription {
  std::vector<std::string> jointNames;
  JointLimits limits;
  double setpointPeriod_s = 0.01;  // how often the driver sends a setpoint (its period)
};

enum class ArmStatusCode { Disconnected, Ready, Moving, Stopped, Fault };
const char* toString(ArmStatusCode s);

enum class ArmError { Ok, NotConnected, Refused, InvalidSetpoint, Timeout, CommunicationError };
// What an arm answers; the driver reconnects or faults by its code (Status.hpp: the convention).
using ArmResult = Result<ArmError>;
const char* toString(ArmResult::Code c);

// The calls, in the order the driver makes them (docs/architecture.md, the driver contract):
// connect in its setup; every period readJointState, and for a running motion one checked
// setpoint; startTrajectory once per accepted trajectory; stop to brake; disconnect on every way
// out. Every arm gets the same calls: an arm that follows setpoints moves to each one, an arm
// that runs whole paths (the robot's run_simple_path) runs the path startTrajectory gave it and
// is watched against each setpoint, so the driver never asks which kind it has.
class ArmInterface : public Functionality {
 public:
  static constexpr const char* kInterfaceName = "star::ArmInterface";

  virtual ArmResult connect(const ArmDescription& arm) = 0;
  // Releases the arm (the robot's session, its lease), braking first if it still moves. Safe to
  // call twice, and when connect failed or never ran. The plugin's cleanupHook() calls it too, so
  // a component that never quits still lets go.
  virtual void disconnect() = 0;
  // Measured joint positions and velocities, stamped with the clock's time.
  virtual ArmResult readJointState(manipulation_msgs::JointState& state) = 0;
  // A trajectory the driver has checked whole is about to run (its first point is within
  // StartTolerance of the measured joints). A path-running arm starts it here.
  virtual ArmResult startTrajectory(const manipulation_msgs::JointTrajectory& checked) = 0;
  // This period's checked setpoint: where the arm must be one period from now, with
  // `velocities` (rad/s) and `accelerations` (rad/s^2) there as feed-forward (an arm takes what
  // its drives take: the P-Rob 3's move_joint takes positions only, with one speed and one
  // acceleration limit). A setpoint-following arm moves to it; a path-running arm refuses a
  // setpoint it would not reach (e.g. one outside the limits) and otherwise only watches. A later
  // setpoint replaces it.
  virtual ArmResult sendJointSetpoint(const std::vector<double>& positions,
                                      const std::vector<double>& velocities,
                                      const std::vector<double>& accelerations) = 0;
  // Brings the arm to rest where it is, within its limits. Stays connected.
  virtual ArmResult stop() = 0;
  // What the arm last said about itself: the driver names it in its fault reports and
  // reconnects a Disconnected arm on `recover`.
  virtual ArmStatusCode status() const = 0;
};

}  // namespace star
