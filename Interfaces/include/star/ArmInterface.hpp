#pragma once
// The narrow boundary between the driver and an arm (simulated, or the robot's onboard node).
// The driver never knows which one is behind it.
#include <string>
#include <vector>

#include "star/ArmKinematicsInterface.hpp"
#include "star/Functionality.hpp"
#include "star/manipulation_msgs/JointState.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"

namespace star {

struct ArmDescription {
  std::vector<std::string> jointNames;
  JointLimits limits;
};

enum class ArmStatusCode { Disconnected, Ready, Moving, Stopped, Fault };
const char* toString(ArmStatusCode s);

struct ArmResult {
  enum class Code { Ok, NotConnected, Refused, InvalidSetpoint, Timeout, CommunicationError };
  Code code = Code::Ok;
  std::string message;
  bool ok() const { return code == Code::Ok; }
  static ArmResult success() { return {}; }
  static ArmResult failure(Code c, std::string why) { return {c, std::move(why)}; }
};
const char* toString(ArmResult::Code c);

class ArmInterface : public Functionality {
 public:
  static constexpr const char* kInterfaceName = "star::ArmInterface";

  virtual ArmResult connect(const ArmDescription& arm) = 0;
  // Measured joint positions and velocities, stamped with the clock's time.
  virtual ArmResult readJointState(manipulation_msgs::JointState& state) = 0;
  // The arm moves towards `positions` (rad) with `velocities` (rad/s) as feed-forward; a later
  // setpoint replaces it.
  virtual ArmResult sendJointSetpoint(const std::vector<double>& positions,
                                      const std::vector<double>& velocities) = 0;
  // Brings the arm to rest where it is.
  virtual ArmResult stop() = 0;
  // An arm that takes a whole trajectory at once (e.g. the robot's run_simple_path) says so; the
  // driver then sends each trajectory once and only watches, checking the arm against it.
  virtual bool takesWholeTrajectories() const { return false; }
  virtual ArmResult sendTrajectory(const manipulation_msgs::JointTrajectory& /*trajectory*/) {
    return ArmResult::failure(ArmResult::Code::Refused, "this arm takes setpoints, not paths");
  }
  virtual ArmStatusCode status() const = 0;
};

}  // namespace star
