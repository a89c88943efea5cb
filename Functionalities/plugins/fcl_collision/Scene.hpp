#pragma once
// The scene file: named obstacles in the robot's base frame.
//   <scene>
//     <halfspace name="table" normal="0 0 1" offset="0"/>   solid where normal . x < offset
//     <box name="crate" size="0.2 0.3 0.1" xyz="0.4 0 0.05" rpy="0 0 0"/>
//     <cylinder name="post" radius="0.05" length="0.6" xyz="0.5 0.3 0.3"/>
//     <sphere name="lamp" radius="0.1" xyz="0 0.6 0.8"/>
//   </scene>
#include <string>
#include <vector>

#include "star/SceneObstacle.hpp"
#include "star/Status.hpp"

namespace star::collision {

// The interface's obstacle and where the file gave it, for messages.
struct Obstacle : SceneObstacle {
  int line = 0;
};

// Errors name the file, the line and the element or attribute.
Expected<std::vector<Obstacle>> loadScene(const std::string& path);

}  // namespace star::collision
