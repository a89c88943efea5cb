#pragma once
// Commands to the arm driver that are not motions (ARCHITECTURE.md, "The driver contract").
// StopCommand on `stop`: brake within the joint limits at once, drop the trajectory, report Idle
// with reason "stopped"; the driver stays Running and connected. Any component may publish it.
// RecoverCommand on `recover`: after a fault (arm_status Error), back to Idle once the cause is
// gone, without restarting the process.
#include <string>

#include "star/TopicTypeName.hpp"

namespace star::manipulation_msgs {

struct StopCommand {
  std::string source;  // who asked (a component, a page): shown in the driver's log
};

struct RecoverCommand {
  std::string source;
};

}  // namespace star::manipulation_msgs

template <>
struct star::TopicTypeName<star::manipulation_msgs::StopCommand> {
  static std::string get() { return "star::manipulation_msgs::StopCommand"; }
};
template <>
struct star::TopicTypeName<star::manipulation_msgs::RecoverCommand> {
  static std::string get() { return "star::manipulation_msgs::RecoverCommand"; }
};
