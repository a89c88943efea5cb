#pragma once
// What every planned straight line must be, checked against the independent reference model:
// shared by the tests of both kinematics plugins.
#include "KinematicsFixture.hpp"

namespace startest {

// The names both plugin tests use (they bring them in with `using namespace startest`).
using prob3ref::Q;
using star::KinematicsStatus;
using star::Transform3D;
using ::testing::HasSubstr;

// The LimitMargin a plugin plans to: the fraction of the velocity and acceleration limits it
// promises never to exceed, so that a setpoint sampled from the plan keeps a reserve.
inline double limitMargin(star::ArmKinematicsInterface& k) {
  const star::PropertyBase* p = k.properties().find("LimitMargin");
  EXPECT_NE(p, nullptr) << "the plugin has no LimitMargin property";
  return p ? std::stod(p->valueText()) : 1.0;
}

// Checks a planned trajectory against the reference: on the line at points and midpoints,
// within limits, within `margin` of the velocity and acceleration limits, ending at the goal.
inline void expectGoodLine(const star::manipulation_msgs::JointTrajectory& traj, const Q& q0,
                           const Eigen::Isometry3d& goal, double margin, const std::string& label) {
  ASSERT_GE(traj.points.size(), 2u) << label;
  const Eigen::Isometry3d a = prob3ref::fk(q0);
  const Eigen::Vector3d pa = a.translation(), pb = goal.translation();
  // The line's rotation: about one axis at a constant rate. At exactly pi the axis sign is a
  // free choice; take the one the trajectory's first step turns about.
  Eigen::AngleAxisd turn(a.linear().transpose() * goal.linear());
  if (turn.angle() > M_PI - 1e-6 && traj.points.size() > 1) {
    const Eigen::AngleAxisd first(a.linear().transpose() *
                                  prob3ref::fk(arr(traj.points[1].positions)).linear());
    if (first.axis().dot(turn.axis()) < 0) turn.axis() = -turn.axis();
  }
  const double len = (pb - pa).norm(), ang = turn.angle();
  auto offLine = [&](const Q& q, double& dpos, double& drot) {
    const Eigen::Isometry3d t = prob3ref::fk(q);
    double f = 0;
    if (len > 1e-9)
      f = std::clamp((t.translation() - pa).dot(pb - pa) / (len * len), 0.0, 1.0);
    else
      f = std::clamp(Eigen::AngleAxisd(a.linear().transpose() * t.linear()).angle() / ang, 0.0,
                     1.0);
    dpos = (t.translation() - (pa + f * (pb - pa))).norm();
    drot = rotationAngle(t.linear(),
                         a.linear() * Eigen::AngleAxisd(f * ang, turn.axis()).toRotationMatrix());
  };
  EXPECT_EQ(traj.points.front().positions, vec(q0)) << label;
  EXPECT_EQ(traj.points.front().time_from_start, 0.0);
  for (size_t i = 0; i < traj.points.size(); ++i) {
    const auto& p = traj.points[i];
    ASSERT_EQ(p.positions.size(), 6u);
    ASSERT_EQ(p.velocities.size(), 6u);
    EXPECT_TRUE(prob3ref::withinLimits(arr(p.positions), -1e-12)) << label << " point " << i;
    double dpos = 0, drot = 0;
    offLine(arr(p.positions), dpos, drot);
    EXPECT_LE(dpos, 0.001) << label << " point " << i;
    EXPECT_LE(drot, 0.01) << label << " point " << i;
    if (i == 0) continue;
    const auto& prev = traj.points[i - 1];
    Q mid{};
    for (size_t j = 0; j < 6; ++j) mid[j] = 0.5 * (p.positions[j] + prev.positions[j]);
    offLine(mid, dpos, drot);
    EXPECT_LE(dpos, 0.001) << label << " midpoint before " << i;
    EXPECT_LE(drot, 0.01) << label << " midpoint before " << i;
    const double dt = p.time_from_start - prev.time_from_start;
    ASSERT_GT(dt, 0) << label << " point " << i;
    for (size_t j = 0; j < 6; ++j) {
      const double v = (p.positions[j] - prev.positions[j]) / dt;
      EXPECT_LE(std::fabs(v), margin * prob3ref::kMaxVelocity[j] * (1 + 1e-9))
          << label << " " << i << " joint " << j + 1;
      const double vPrev = i == 1 ? 0.0
                                  : (prev.positions[j] - traj.points[i - 2].positions[j]) /
                                        (prev.time_from_start - traj.points[i - 2].time_from_start);
      const double span =
          i == 1 ? dt : 0.5 * (p.time_from_start - traj.points[i - 2].time_from_start);
      EXPECT_LE(std::fabs(v - vPrev) / span, margin * prob3ref::kMaxAcceleration[j] * (1 + 1e-6))
          << label << " accel at " << i << " joint " << j;
    }
  }
  const Eigen::Isometry3d end = prob3ref::fk(arr(traj.points.back().positions));
  EXPECT_LT((end.translation() - goal.translation()).norm(), 1e-5) << label;
  EXPECT_LT(rotationAngle(end.linear(), goal.linear()), 1e-5) << label;
  for (double v : traj.points.back().velocities) EXPECT_EQ(v, 0.0);
}

}  // namespace startest
