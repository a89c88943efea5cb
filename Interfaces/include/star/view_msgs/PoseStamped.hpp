#pragma once
// A pose in a named frame at a time: the shape of geometry_msgs/PoseStamped.
#include <string>

#include "star/Topic.hpp"
#include "star/Transform3D.hpp"
#include "star/view_msgs/Header.hpp"

namespace star::view_msgs {

struct PoseStamped {
  Header header;
  Transform3D pose;
};

}  // namespace star::view_msgs

STAR_TOPIC_TYPE_NAME(star::view_msgs::PoseStamped);
