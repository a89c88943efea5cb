#pragma once
// Poses along a path in one frame: the shape of nav_msgs/Path (e.g. the tool's planned line).
#include <string>
#include <vector>

#include "star/Topic.hpp"
#include "star/Transform3D.hpp"

namespace star::view_msgs {

struct Path {
  double stamp = 0;   // s, on the deployment's clock
  std::string frame;  // e.g. base_link
  std::vector<Transform3D> poses;
};

}  // namespace star::view_msgs

STAR_TOPIC_TYPE_NAME(star::view_msgs::Path);
