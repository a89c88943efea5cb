#pragma once
// Commands to the arm driver that are not motions (docs/architecture.md, the driver contract).
// StopCommand on `stop`: brake within the joint limits at once, drop the trajectory, report Idle
// with reason "stopped"; the driver stays Running and connected. Any component may publish it.
// A stop also cancels every motion command issued at or before it that has not reached the
// driver yet (one still being planned, or on its way over a transport), and every trajectory
// that reaches the driver in the same cycle as the stop: a Stop sent right after an Execute
// wins, whichever of the two arrives first (docs/architecture.md, "Stop wins").
// RecoverCommand on `recover`: after a fault (arm_status Error), back to Idle once the cause is
// gone, without restarting the process.
#include <string>

#include "star/TopicTypeName.hpp"

namespace star::manipulation_msgs {

struct StopCommand {
  std::string source;    // who asked (a component, a page): shown in the driver's log
  double issued_at = 0;  // s on the sender's clock when it was sent; 0: when the driver reads it
};

struct RecoverCommand {
  std::string source;
};

}  // namespace star::manipulation_msgs

STAR_TOPIC_TYPE_NAME(star::manipulation_msgs::StopCommand);
STAR_TOPIC_TYPE_NAME(star::manipulation_msgs::RecoverCommand);
