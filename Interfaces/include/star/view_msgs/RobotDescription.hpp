#pragma once
// The robot's model for a viewer: the URDF text. Over ROS it is the parameter named by the
// topic (robot_description), which robot_state_publisher and RViz read.
#include <string>

#include "star/Topic.hpp"

namespace star::view_msgs {

struct RobotDescription {
  std::string urdf;  // the URDF document itself, not a file name
};

}  // namespace star::view_msgs

template <>
struct star::TopicTypeName<star::view_msgs::RobotDescription> {
  static std::string get() { return "star::view_msgs::RobotDescription"; }
};
