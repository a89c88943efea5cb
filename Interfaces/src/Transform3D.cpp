#include "star/Transform3D.hpp"

#include <algorithm>
#include <cmath>

namespace star {

Transform3D Transform3D::fromXYZRPY(double x, double y, double z, double roll, double pitch,
                                    double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  // Rz(yaw) * Ry(pitch) * Rx(roll)
  return Transform3D({x, y, z}, {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
                                 sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,  //
                                 -sp, cp * sr, cp * cr});
}

Transform3D::Vector Transform3D::rpy() const {
  const double pitch = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  constexpr double kGimbal = 1e-12;
  if (std::fabs(pitch) > M_PI / 2 - kGimbal) return {0.0, pitch, std::atan2(-r(0, 1), r(1, 1))};
  return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
}

PoseRPY Transform3D::toPose() const {
  const Vector a = rpy();
  return PoseRPY{position_[0], position_[1], position_[2], a[0], a[1], a[2]};
}

Transform3D Transform3D::operator*(const Transform3D& o) const {
  Matrix m{};
  Vector p{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += r(i, k) * o.r(k, j);
      m[static_cast<size_t>(i * 3 + j)] = s;
    }
    double s = position_[static_cast<size_t>(i)];
    for (int k = 0; k < 3; ++k) s += r(i, k) * o.position_[static_cast<size_t>(k)];
    p[static_cast<size_t>(i)] = s;
  }
  return Transform3D(p, m);
}

Transform3D Transform3D::inverse() const {
  Matrix m{};
  Vector p{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[static_cast<size_t>(i * 3 + j)] = r(j, i);
  for (int i = 0; i < 3; ++i) {
    double s = 0;
    for (int k = 0; k < 3; ++k) s -= r(k, i) * position_[static_cast<size_t>(k)];
    p[static_cast<size_t>(i)] = s;
  }
  return Transform3D(p, m);
}

bool Transform3D::isFinite() const {
  return std::all_of(position_.begin(), position_.end(),
                     [](double v) { return std::isfinite(v); }) &&
         std::all_of(rotation_.begin(), rotation_.end(), [](double v) { return std::isfinite(v); });
}

double positionDistance(const Transform3D& a, const Transform3D& b) {
  const auto& p = a.position();
  const auto& q = b.position();
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                   (p[2] - q[2]) * (p[2] - q[2]));
}

double distanceToSegment(const Transform3D& p, const Transform3D& a, const Transform3D& b) {
  const auto &x = p.position(), &s = a.position(), &e = b.position();
  double ab2 = 0, t = 0;
  for (size_t i = 0; i < 3; ++i) {
    ab2 += (e[i] - s[i]) * (e[i] - s[i]);
    t += (x[i] - s[i]) * (e[i] - s[i]);
  }
  t = ab2 > 0 ? std::clamp(t / ab2, 0.0, 1.0) : 0.0;
  double d2 = 0;
  for (size_t i = 0; i < 3; ++i)
    d2 += (x[i] - (s[i] + t * (e[i] - s[i]))) * (x[i] - (s[i] + t * (e[i] - s[i])));
  return std::sqrt(d2);
}

double rotationDistance(const Transform3D& a, const Transform3D& b) {
  // trace(Ra^T Rb) = 1 + 2 cos(angle)
  double trace = 0;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i) trace += a.r(i, k) * b.r(i, k);
  const double c = std::clamp((trace - 1.0) / 2.0, -1.0, 1.0);
  // acos loses precision near 0; use the skew part there.
  if (c > 0.99) {
    const double sx =
        0.5 * ((a.r(0, 2) * b.r(0, 1) + a.r(1, 2) * b.r(1, 1) + a.r(2, 2) * b.r(2, 1)) -
               (a.r(0, 1) * b.r(0, 2) + a.r(1, 1) * b.r(1, 2) + a.r(2, 1) * b.r(2, 2)));
    const double sy =
        0.5 * ((a.r(0, 0) * b.r(0, 2) + a.r(1, 0) * b.r(1, 2) + a.r(2, 0) * b.r(2, 2)) -
               (a.r(0, 2) * b.r(0, 0) + a.r(1, 2) * b.r(1, 0) + a.r(2, 2) * b.r(2, 0)));
    const double sz =
        0.5 * ((a.r(0, 1) * b.r(0, 0) + a.r(1, 1) * b.r(1, 0) + a.r(2, 1) * b.r(2, 0)) -
               (a.r(0, 0) * b.r(0, 1) + a.r(1, 0) * b.r(1, 1) + a.r(2, 0) * b.r(2, 1)));
    return std::asin(std::min(1.0, std::sqrt(sx * sx + sy * sy + sz * sz)));
  }
  return std::acos(c);
}

}  // namespace star
