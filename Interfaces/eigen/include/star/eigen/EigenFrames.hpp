#pragma once
// Transform3D <-> Eigen, the one adapter for code that does its math with Eigen (Transform3D's
// own, the closed-form kinematics, the collision model, the ROS transport, the tests). It has an
// include folder and a target of its own (star_eigen_frames, which brings Eigen): no header of
// Interfaces includes it, so that no Eigen type crosses a boundary. Not installed. Inline: the
// views are free, and an exported function of a shared library is not inlined.
#include <Eigen/Geometry>
#include <cmath>

#include "star/Transform3D.hpp"

namespace star {

using EigenRowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// A Transform3D's rotation and position, seen in place (no copy).
inline Eigen::Map<const EigenRowMajor3> eigenRotation(const Transform3D& t) {
  return Eigen::Map<const EigenRowMajor3>(t.rotation().data());
}
inline Eigen::Map<const Eigen::Vector3d> eigenPosition(const Transform3D& t) {
  return Eigen::Map<const Eigen::Vector3d>(t.position().data());
}

inline Transform3D fromEigen(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation) {
  Transform3D::Matrix m;
  Eigen::Map<EigenRowMajor3>(m.data()) = rotation;
  return Transform3D({position.x(), position.y(), position.z()}, m);
}
inline Transform3D fromEigen(const Eigen::Isometry3d& t) {
  return fromEigen(t.translation(), t.linear());
}

// A pose as messages carry it, a position and a quaternion: the quaternion normalised. One that
// is not finite or of zero length is no rotation: it becomes NaN, which receivers refuse
// (Eigen's normalized() leaves a zero quaternion as it is, and its matrix is the identity).
inline Transform3D fromPositionQuaternion(const Eigen::Vector3d& position, Eigen::Quaterniond q) {
  const double n = q.norm();
  if (n > 0 && std::isfinite(n))
    q.coeffs() /= n;
  else
    q.coeffs().setConstant(std::nan(""));
  return fromEigen(position, q.toRotationMatrix());
}

inline Eigen::Isometry3d toEigen(const Transform3D& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = eigenRotation(t);
  out.translation() = eigenPosition(t);
  return out;
}

}  // namespace star
