#pragma once
// A joint-space trajectory: the shape of trajectory_msgs/JointTrajectory, without ROS types.
#include <cstdint>
#include <string>
#include <vector>

#include "star/TopicTypeName.hpp"

namespace star::manipulation_msgs {

struct JointTrajectoryPoint {
  std::vector<double> positions;   // rad
  std::vector<double> velocities;  // rad/s
  double time_from_start = 0;      // s
};

struct JointTrajectory {
  uint64_t command_id = 0;     // the ToolMotionCommand it executes
  bool straight_line = false;  // the tool moves along a line from the first to the last point
  // When the command it executes was issued (s, the sender's clock; 0: unknown): a stop issued
  // at or after it cancels it (DriverCommands.hpp).
  double issued_at = 0;
  std::vector<std::string> joint_names;
  std::vector<JointTrajectoryPoint> points;
  double duration() const { return points.empty() ? 0.0 : points.back().time_from_start; }
};

}  // namespace star::manipulation_msgs

STAR_TOPIC_TYPE_NAME(star::manipulation_msgs::JointTrajectory);
