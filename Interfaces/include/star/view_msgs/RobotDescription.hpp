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

STAR_TOPIC_TYPE_NAME(star::view_msgs::RobotDescription);
