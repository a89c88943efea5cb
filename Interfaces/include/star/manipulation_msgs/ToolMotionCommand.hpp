#pragma once
// "Move the tool to this pose": along a straight line (LINEAR) or by a joint-space motion (JOINT).
#include <cstdint>
#include <string>

#include "star/TopicTypeName.hpp"
#include "star/Transform3D.hpp"

namespace star::manipulation_msgs {

struct ToolMotionCommand {
  enum class Motion { Linear, Joint };
  uint64_t id = 0;     // echoed in the ArmStatus messages that answer it
  Transform3D target;  // tool pose in the base frame
  Motion motion = Motion::Linear;
  double speed_scale = 1.0;  // (0, 1]: fraction of the speed limits
};

inline const char* toString(ToolMotionCommand::Motion m) {
  return m == ToolMotionCommand::Motion::Linear ? "LINEAR" : "JOINT";
}

}  // namespace star::manipulation_msgs

template <>
struct star::TopicTypeName<star::manipulation_msgs::ToolMotionCommand> {
  static std::string get() { return "star::manipulation_msgs::ToolMotionCommand"; }
};
