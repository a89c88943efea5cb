// Transform3D's math on Eigen: the header keeps plain arrays, so that no Eigen type crosses the
// boundary; here they are mapped in place, without copies (star/eigen/EigenFrames.hpp).
#include "star/Transform3D.hpp"

#include <algorithm>
#include <cmath>

#include "star/eigen/EigenFrames.hpp"

namespace star {

Transform3D Transform3D::fromXYZRPY(double x, double y, double z, double roll, double pitch,
                                    double yaw) {
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return fromEigen({x, y, z}, r);
}

Transform3D::Vector Transform3D::rpy() const {
  // Eigen's eulerAngles() keeps the first angle in [0, pi]; the project's convention keeps
  // pitch in [-pi/2, pi/2] and puts a gimbal lock's whole turn into yaw, so it is read off the
  // matrix here.
  const double pitch = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  constexpr double kGimbal = 1e-12;
  if (std::fabs(pitch) > M_PI / 2 - kGimbal) return {0.0, pitch, std::atan2(-r(0, 1), r(1, 1))};
  return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
}

Transform3D Transform3D::operator*(const Transform3D& o) const {
  const auto a = eigenRotation(*this);
  return fromEigen(eigenPosition(*this) + a * eigenPosition(o), a * eigenRotation(o));
}

Transform3D Transform3D::inverse() const {
  const auto a = eigenRotation(*this);
  return fromEigen(-(a.transpose() * eigenPosition(*this)), a.transpose());
}

bool Transform3D::isFinite() const {
  return eigenPosition(*this).allFinite() && eigenRotation(*this).allFinite();
}

double positionDistance(const Transform3D& a, const Transform3D& b) {
  return (eigenPosition(a) - eigenPosition(b)).norm();
}

double distanceToSegment(const Transform3D& p, const Transform3D& a, const Transform3D& b) {
  const Eigen::Vector3d s = eigenPosition(a), d = eigenPosition(b) - s, x = eigenPosition(p) - s;
  const double length2 = d.squaredNorm();
  const double t = length2 > 0 ? std::clamp(x.dot(d) / length2, 0.0, 1.0) : 0.0;
  return (x - t * d).norm();
}

double rotationDistance(const Transform3D& a, const Transform3D& b) {
  // The angle of Ra^T Rb from its cosine (the trace) and its sine (the skew part) together:
  // atan2 of the two is accurate across [0, pi], where acos of the trace alone would lose
  // digits near 0 and asin of the skew part near pi.
  const Eigen::Matrix3d r = eigenRotation(a).transpose() * eigenRotation(b);
  const Eigen::Vector3d twiceSinAxis(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  return std::atan2(0.5 * twiceSinAxis.norm(), 0.5 * (r.trace() - 1));
}

}  // namespace star
