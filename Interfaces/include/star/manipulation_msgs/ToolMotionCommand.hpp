#pragma once
// "Move the tool to this pose": along a straight line (LINEAR) or by a joint-space motion (JOINT).
// Plan, then execute (ARCHITECTURE.md, "The driver contract"): a PlanOnly command is planned and
// published on planned_trajectory, and nothing moves; an Execute command with the same id runs
// exactly that plan. PlanAndExecute (the default) plans and runs at once.
#include <cstdint>
#include <string>

#include "star/TopicTypeName.hpp"
#include "star/Transform3D.hpp"

namespace star::manipulation_msgs {

struct ToolMotionCommand {
  enum class Motion { Linear, Joint };
  enum class Mode { PlanAndExecute, PlanOnly, Execute };
  uint64_t id = 0;     // echoed in the ArmStatus messages that answer it; Execute: the plan's id
  Transform3D target;  // tool pose in the base frame (Execute: unused, the plan has it)
  Motion motion = Motion::Linear;
  double speed_scale = 1.0;  // (0, 1]: fraction of the speed limits
  Mode mode = Mode::PlanAndExecute;
};

inline const char* toString(ToolMotionCommand::Motion m) {
  return m == ToolMotionCommand::Motion::Linear ? "LINEAR" : "JOINT";
}

inline const char* toString(ToolMotionCommand::Mode m) {
  switch (m) {
    case ToolMotionCommand::Mode::PlanAndExecute:
      return "plan and execute";
    case ToolMotionCommand::Mode::PlanOnly:
      return "plan only";
    case ToolMotionCommand::Mode::Execute:
      return "execute";
  }
  return "?";
}

}  // namespace star::manipulation_msgs

template <>
struct star::TopicTypeName<star::manipulation_msgs::ToolMotionCommand> {
  static std::string get() { return "star::manipulation_msgs::ToolMotionCommand"; }
};
