#pragma once
// When and in which frame a viewer's message holds: the shape of std_msgs/Header (no seq).
#include <string>

namespace star::view_msgs {

struct Header {
  double stamp = 0;   // s, on the deployment's clock
  std::string frame;  // e.g. base_link
};

}  // namespace star::view_msgs
