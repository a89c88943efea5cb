#pragma once
// Joint positions and velocities at a time: the shape of sensor_msgs/JointState.
#include <string>
#include <vector>

#include "star/TopicTypeName.hpp"

namespace star::manipulation_msgs {

struct JointState {
  double stamp = 0;  // s, on the deployment's clock
  std::vector<std::string> names;
  std::vector<double> positions;   // rad
  std::vector<double> velocities;  // rad/s
};

}  // namespace star::manipulation_msgs

STAR_TOPIC_TYPE_NAME(star::manipulation_msgs::JointState);
