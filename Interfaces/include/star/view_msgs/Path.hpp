#pragma once
// Poses along a path in one frame: the shape of nav_msgs/Path (e.g. the tool's planned line).
#include <string>
#include <vector>

#include "star/Topic.hpp"
#include "star/Transform3D.hpp"
#include "star/view_msgs/Header.hpp"

namespace star::view_msgs {

struct Path {
  Header header;
  std::vector<Transform3D> poses;
};

}  // namespace star::view_msgs

STAR_TOPIC_TYPE_NAME(star::view_msgs::Path);
