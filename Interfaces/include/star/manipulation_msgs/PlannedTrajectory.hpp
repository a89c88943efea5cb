#pragma once
// What ToolControlActivity planned for a ToolMotionCommand, on planned_trajectory: the joint
// trajectory it sends (or, for a PlanOnly command, keeps until an Execute names its id), the
// joints it starts from, and where the tool goes (the forward kinematics of every point), so
// that a view can draw the plan without kinematics of its own.
#include <cstdint>
#include <string>
#include <vector>

#include "star/Topic.hpp"
#include "star/Transform3D.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"

namespace star::manipulation_msgs {

struct PlannedTrajectory {
  uint64_t id = 0;                    // the ToolMotionCommand's
  bool awaiting_execute = false;      // PlanOnly: kept; nothing moves until an Execute names id
  std::vector<double> start_joints;   // rad: the measured joints the plan starts from
  JointTrajectory trajectory;         // exactly what joint_trajectory gets on execution
  std::vector<Transform3D> tcp_path;  // the tool pose at each trajectory point
};

}  // namespace star::manipulation_msgs

STAR_TOPIC_TYPE_NAME(star::manipulation_msgs::PlannedTrajectory);
