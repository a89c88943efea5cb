#pragma once
// "Move the tool to this pose": along a straight line (LINEAR) or by a joint-space motion (JOINT).
// Plan, then execute (docs/architecture.md, the driver contract): a PlanOnly command is planned and
// published on planned_trajectory, and nothing moves; an Execute command with the same id runs
// exactly that plan. PlanAndExecute (the default) plans and runs at once.
#include <cstdint>
#include <string>

#include "star/TopicTypeName.hpp"
#include "star/Transform3D.hpp"

namespace star::manipulation_msgs {

// The slowest motion a command may ask for: slower ones take hours (1e-9: 48 years) or, near 0,
// have no finite duration at all.
inline constexpr double kMinSpeedScale = 0.01;

struct ToolMotionCommand {
  enum class Motion { Linear, Joint };
  enum class Mode { PlanAndExecute, PlanOnly, Execute };
  uint64_t id = 0;     // echoed in the ArmStatus messages that answer it; Execute: the plan's id
  Transform3D target;  // tool pose in the base frame (Execute: unused, the plan has it)
  Motion motion = Motion::Linear;
  double speed_scale = 1.0;  // [kMinSpeedScale, 1]: fraction of the speed limits
  Mode mode = Mode::PlanAndExecute;
  // s on the sender's clock when it was sent (0: when the driver reads it). A stop issued at or
  // after this time cancels the command, even if the stop reaches the driver first.
  double issued_at = 0;
};

inline const char* toString(ToolMotionCommand::Motion m) {
  switch (m) {
    case ToolMotionCommand::Motion::Linear:
      return "LINEAR";
    case ToolMotionCommand::Motion::Joint:
      return "JOINT";
  }
  return "?";  // a value from outside (a transport) that is neither: the driver refuses it
}

// A motion and a mode that are one of the enumerators (a transport can carry any number).
inline bool isKnown(ToolMotionCommand::Motion m) {
  return m == ToolMotionCommand::Motion::Linear || m == ToolMotionCommand::Motion::Joint;
}
inline bool isKnown(ToolMotionCommand::Mode m) {
  return m == ToolMotionCommand::Mode::PlanAndExecute || m == ToolMotionCommand::Mode::PlanOnly ||
         m == ToolMotionCommand::Mode::Execute;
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

STAR_TOPIC_TYPE_NAME(star::manipulation_msgs::ToolMotionCommand);
