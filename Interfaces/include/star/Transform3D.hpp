#pragma once
// A rigid transform (metres; rotation matrix), with the project's RPY convention:
// roll, pitch, yaw about the FIXED x, y, z axes, applied x then y then z, so
// R = Rz(yaw) * Ry(pitch) * Rx(roll) (the same as KDL::Rotation::RPY).
#include <array>

#include "star/Property.hpp"

namespace star {

class Transform3D {
 public:
  using Vector = std::array<double, 3>;
  using Matrix = std::array<double, 9>;  // row-major

  Transform3D() = default;  // identity
  Transform3D(const Vector& position, const Matrix& rotation)
      : position_(position), rotation_(rotation) {}

  static Transform3D fromXYZRPY(double x, double y, double z, double roll, double pitch,
                                double yaw);
  static Transform3D fromPose(const PoseRPY& p) {
    return fromXYZRPY(p.x, p.y, p.z, p.roll, p.pitch, p.yaw);
  }
  // roll, pitch, yaw; at pitch = +-pi/2 roll is 0 and yaw carries the whole rotation about z.
  Vector rpy() const;

  const Vector& position() const { return position_; }
  const Matrix& rotation() const { return rotation_; }
  double r(int row, int col) const { return rotation_[static_cast<size_t>(row * 3 + col)]; }

  Transform3D operator*(const Transform3D& other) const;
  Transform3D inverse() const;
  bool isFinite() const;

 private:
  Vector position_{0, 0, 0};
  Matrix rotation_{1, 0, 0, 0, 1, 0, 0, 0, 1};
};

// Euclidean distance between the origins (m).
double positionDistance(const Transform3D& a, const Transform3D& b);
// Distance of p's origin from the segment between a's and b's origins (m).
double distanceToSegment(const Transform3D& p, const Transform3D& a, const Transform3D& b);
// Angle of the rotation that takes a's orientation to b's (rad, in [0, pi]).
double rotationDistance(const Transform3D& a, const Transform3D& b);

}  // namespace star
