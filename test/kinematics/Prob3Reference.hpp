#pragma once
// An independent model of the P-Rob 3 for tests, written from docs/prob3.md with Eigen
// only (no KDL, no URDF): FK as the product of the joint transforms, and the closed-form IK of
// its spherical-wrist geometry, used as an oracle for what is reachable on a branch.
#include <Eigen/Geometry>

#include <algorithm>

#include <array>
#include <cmath>
#include <optional>
#include <random>

namespace prob3ref {

using Q = std::array<double, 6>;
constexpr std::array<double, 6> kOffsetZ = {0.212, 0.1505, 0.290, 0.164, 0.1455, 0.129};
constexpr double kFlange = 0.0985, kTool = 0.189;
constexpr std::array<char, 6> kAxis = {'z', 'y', 'y', 'z', 'y', 'z'};
constexpr Q kLower = {-2.95903, -1.91148, -1.99927, -2.95153, -1.99770, -2.95833};
constexpr Q kUpper = {2.95903, 1.91148, 1.99927, 2.95153, 1.99770, 2.95833};
constexpr Q kMaxVelocity = {1.74533, 1.74533, 2.44346, 2.79253, 2.79253, 2.79253};
constexpr Q kMaxAcceleration = {2.61799, 2.61799, 4.36332, 3.49066, 3.49066, 6.98132};
// Closed-form parameters (docs/prob3.md, "Numbers the tests check"): shoulder height, upper arm,
// forearm to wrist, wrist to tcp.
constexpr double c1 = 0.3625, c2 = 0.290, c3 = 0.3095, c4 = 0.4165;

inline Eigen::Isometry3d fk(const Q& q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (size_t i = 0; i < 6; ++i) {
    t.translate(Eigen::Vector3d(0, 0, kOffsetZ[i]));
    t.rotate(Eigen::AngleAxisd(
        q[i], kAxis[i] == 'z' ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY()));
  }
  t.translate(Eigen::Vector3d(0, 0, kFlange + kTool));
  return t;
}

// R = Rz(yaw) Ry(pitch) Rx(roll)
inline Eigen::Matrix3d rpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

inline bool withinLimits(const Q& q, double margin = 0) {
  for (size_t i = 0; i < 6; ++i)
    if (q[i] < kLower[i] + margin || q[i] > kUpper[i] - margin) return false;
  return true;
}

// Branch: shoulder (q1 toward the wrist centre or away), elbow (sign of q3), wrist (sign of q5).
struct Branch {
  bool shoulderBack = false;
  bool elbowNegative = false;
  bool wristNegative = false;
};

inline Branch branchOf(const Q& q) {
  // Reconstruct the branch from a configuration: shoulder back if the wrist centre lies behind
  // joint 1's x axis, i.e. the arm leans backwards (q2 + q3 effect, measured on the solution).
  const Eigen::Isometry3d t = fk(q);
  const Eigen::Vector3d w = t.translation() - c4 * t.linear().col(2);
  const double forward = std::cos(q[0]) * w.x() + std::sin(q[0]) * w.y();
  return Branch{forward < 0, q[2] < 0, q[4] < 0};
}

// Closed-form IK on one branch; nullopt where that branch has no solution (out of reach).
inline std::optional<Q> ik(const Eigen::Isometry3d& pose, const Branch& b) {
  const Eigen::Matrix3d& R = pose.linear();
  const Eigen::Vector3d w = pose.translation() - c4 * R.col(2);
  const double rxy = std::hypot(w.x(), w.y());
  Q q{};
  q[0] = std::atan2(w.y(), w.x());
  double r = rxy;
  if (b.shoulderBack) {
    q[0] += q[0] > 0 ? -M_PI : M_PI;
    r = -rxy;
  }
  const double h = w.z() - c1;
  const double cos3 = (r * r + h * h - c2 * c2 - c3 * c3) / (2 * c2 * c3);
  if (cos3 > 1 || cos3 < -1) return std::nullopt;
  q[2] = std::acos(cos3) * (b.elbowNegative ? -1 : 1);
  q[1] = std::atan2(r, h) - std::atan2(c3 * std::sin(q[2]), c2 + c3 * std::cos(q[2]));
  const Eigen::Matrix3d R03 = (Eigen::AngleAxisd(q[0], Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(q[1] + q[2], Eigen::Vector3d::UnitY()))
                                  .toRotationMatrix();
  const Eigen::Matrix3d m = R03.transpose() * R;  // = Rz(q4) Ry(q5) Rz(q6)
  q[4] = std::atan2(std::hypot(m(0, 2), m(1, 2)), m(2, 2)) * (b.wristNegative ? -1 : 1);
  const double s5 = b.wristNegative ? -1 : 1;
  q[3] = std::atan2(s5 * m(1, 2), s5 * m(0, 2));
  q[5] = std::atan2(s5 * m(2, 1), -s5 * m(2, 0));
  return q;
}

// True when every point of the straight line from fk(q0) to goal, 1 mm / 0.01 rad apart, has a
// solution on q0's branch that is within the limits by `margin`, away from the elbow and wrist
// singularities (|sin q3|, |sin q5| >= singular) and from the joint-1 axis (wrist centre at least
// `axisDistance` from it), and moves each joint by at most 0.05 rad from the previous point.
inline bool lineFeasibleOnBranch(const Q& q0, const Eigen::Isometry3d& goal, double margin,
                                 double singular, double axisDistance) {
  const Branch branch = branchOf(q0);
  const Eigen::Isometry3d a = fk(q0);
  const Eigen::Quaterniond qa(a.linear()), qb(goal.linear());
  const double len = (goal.translation() - a.translation()).norm();
  const int n = std::max(1, int(std::ceil(std::max(len / 0.001, qa.angularDistance(qb) / 0.01))));
  Q prev = q0;
  for (int i = 0; i <= n; ++i) {
    const double f = double(i) / n;
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation() = a.translation() + f * (goal.translation() - a.translation());
    p.linear() = qa.slerp(f, qb).toRotationMatrix();
    auto q = ik(p, branch);
    if (!q || !withinLimits(*q, margin)) return false;
    if (std::fabs(std::sin((*q)[4])) < singular || std::fabs(std::sin((*q)[2])) < singular)
      return false;
    const Eigen::Vector3d w = p.translation() - c4 * p.linear().col(2);
    if (std::hypot(w.x(), w.y()) < axisDistance) return false;
    for (size_t j = 0; j < 6; ++j)
      if (std::fabs((*q)[j] - prev[j]) > 0.05) return false;
    prev = *q;
  }
  return true;
}

inline Q randomWithinLimits(std::mt19937& rng, double margin = 0) {
  Q q{};
  for (size_t i = 0; i < 6; ++i)
    q[i] = std::uniform_real_distribution<double>(kLower[i] + margin, kUpper[i] - margin)(rng);
  return q;
}

}  // namespace prob3ref
