#pragma once
// Solid shapes to draw, in one frame (e.g. the scene's obstacles): over ROS, a
// visualization_msgs/MarkerArray that replaces every shape drawn before under the same topic.
#include <array>
#include <string>
#include <vector>

#include "star/Topic.hpp"
#include "star/Transform3D.hpp"
#include "star/view_msgs/Header.hpp"

namespace star::view_msgs {

struct Shape {
  enum class Kind { Box, Cylinder, Sphere };  // a cylinder's axis is its z
  Kind kind = Kind::Box;
  std::string name;
  Transform3D pose;
  // Extents along the shape's own axes (m): a box's sides; a cylinder's diameter, diameter,
  // length; a sphere's diameter three times (the scale of a ROS marker).
  std::array<double, 3> size{0, 0, 0};
  std::array<float, 4> rgba{0.5F, 0.5F, 0.5F, 1.0F};
};

struct Shapes {
  Header header;
  std::vector<Shape> shapes;
};

}  // namespace star::view_msgs

STAR_TOPIC_TYPE_NAME(star::view_msgs::Shapes);
