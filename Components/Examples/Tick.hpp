#pragma once
// The example deployment's message: a numbered tick with the sender's clock time.
#include <cstdint>
#include <string>

#include "star/TopicTypeName.hpp"

namespace star::examples {
struct Tick {
  int64_t sequence = 0;
  double time_s = 0;
};
}  // namespace star::examples

STAR_TOPIC_TYPE_NAME(star::examples::Tick);
