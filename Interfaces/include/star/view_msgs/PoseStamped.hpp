#pragma once
// A pose in a named frame at a time: the shape of geometry_msgs/PoseStamped.
#include <string>

#include "star/Topic.hpp"
#include "star/Transform3D.hpp"

namespace star::view_msgs {

struct PoseStamped {
  double stamp = 0;   // s, on the deployment's clock
  std::string frame;  // e.g. base_link
  Transform3D pose;
};

}  // namespace star::view_msgs

STAR_TOPIC_TYPE_NAME(star::view_msgs::PoseStamped);
