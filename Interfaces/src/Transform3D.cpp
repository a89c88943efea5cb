// Transform3D's math on Eigen: the header keeps plain arrays, so that no Eigen type crosses the
// boundary; here they are mapped in place, without copies.
#include "star/Transform3D.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace star {

namespace {

using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Eigen::Map<const RowMajor3> rotationOf(const Transform3D& t) {
  return Eigen::Map<const RowMajor3>(t.rotation().data());
}
Eigen::Map<const Eigen::Vector3d> positionOf(const Transform3D& t) {
  return Eigen::Map<const Eigen::Vector3d>(t.position().data());
}

Transform3D fromEigen(const Eigen::Vector3d& p, const Eigen::Matrix3d& r) {
  Transform3D::Matrix m;
  Eigen::Map<RowMajor3>(m.data()) = r;
  return Transform3D({p.x(), p.y(), p.z()}, m);
}

}  // namespace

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
  const auto a = rotationOf(*this);
  return fromEigen(positionOf(*this) + a * positionOf(o), a * rotationOf(o));
}

Transform3D Transform3D::inverse() const {
  const auto a = rotationOf(*this);
  return fromEigen(-(a.transpose() * positionOf(*this)), a.transpose());
}

bool Transform3D::isFinite() const {
  return positionOf(*this).allFinite() && rotationOf(*this).allFinite();
}

double positionDistance(const Transform3D& a, const Transform3D& b) {
  return (positionOf(a) - positionOf(b)).norm();
}

double distanceToSegment(const Transform3D& p, const Transform3D& a, const Transform3D& b) {
  const Eigen::Vector3d s = positionOf(a), d = positionOf(b) - s, x = positionOf(p) - s;
  const double length2 = d.squaredNorm();
  const double t = length2 > 0 ? std::clamp(x.dot(d) / length2, 0.0, 1.0) : 0.0;
  return (x - t * d).norm();
}

double rotationDistance(const Transform3D& a, const Transform3D& b) {
  // The angle of Ra^T Rb from its cosine (the trace) and its sine (the skew part) together:
  // atan2 of the two is accurate across [0, pi], where acos of the trace alone would lose
  // digits near 0 and asin of the skew part near pi.
  const Eigen::Matrix3d r = rotationOf(a).transpose() * rotationOf(b);
  const Eigen::Vector3d twiceSinAxis(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  return std::atan2(0.5 * twiceSinAxis.norm(), 0.5 * (r.trace() - 1));
}

}  // namespace star
