#pragma once
// The fastest joint seen so far: JointSpeedWatch publishes it on peak_speed when it grows.
#include <string>

#include "star/Topic.hpp"

namespace my {

struct PeakSpeed {
  double stamp = 0;  // s, of the joint state that set it
  int joint = -1;    // index, base to tip (-1: no joint state yet)
  double speed = 0;  // rad/s, absolute
};

}  // namespace my

// The name errors print for this type (a port of another type on the same topic, say), instead
// of the compiler's mangled one.
STAR_TOPIC_TYPE_NAME(my::PeakSpeed);
