// The JogController on the real KDL kinematics and FCL collision plugins: into the table, through
// a wrist singularity, the deadman, joint limits, the way out, bad commands.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "JogRig.hpp"
#include "star/trajectory/JerkLimitedProfile.hpp"

namespace {

using star::jogging::JogCause;
using star::jogging::JogState;
using star::manipulation_msgs::JogCommand;
using startest::JogRig;

// The tool pointing down 0.245 m above the table (q2 + q3 + q5 = pi), in front of the base.
const std::vector<double> kAboveTable = {0, 0.3, 1.2, 0, 1.6415927, 0};

double toolZ(JogRig& rig, const std::vector<double>& q) {
  star::Transform3D t;
  EXPECT_TRUE(rig.kinematics().computeDirectKinematics(q, t).ok());
  return t.position()[2];
}

TEST(JogIntoTheTable, AtFullSpeedStopsWithTheToolAtLeastThePaddingAboveIt) {
  JogRig rig;
  ASSERT_TRUE(rig.start(kAboveTable)) << rig.status.message();
  const JogCommand down = startest::twist(JogCommand::Frame::Base, {0, 0, -1, 0, 0, 0});
  rig.run(400, [&](int) { return &down; });
  startest::expectWithinLimits(rig.records, kAboveTable, rig.limits(), rig.settings.period_s);
  double lowest = INFINITY;
  bool slowed = false;
  for (const auto& r : rig.records) {
    lowest = std::min(lowest, r.clearance);
    slowed = slowed || (r.step.state == JogState::Slowed && r.step.cause == JogCause::Obstacle);
  }
  // Clearance is between padded shapes: >= 0 keeps the padding.
  EXPECT_GE(lowest, 0.0);
  EXPECT_TRUE(slowed) << "it went down without slowing";
  const auto& last = rig.records.back();
  EXPECT_EQ(last.step.state, JogState::Stopped);
  EXPECT_EQ(last.step.cause, JogCause::Obstacle);
  EXPECT_TRUE(rig.controller.atRest());
  // It got close: within the slowdown distance of the table, not stopped far above.
  EXPECT_LT(last.clearance, rig.settings.slowdownClearance);
  std::string text;
  rig.controller.describe(last.step, text);
  EXPECT_THAT(text, ::testing::HasSubstr("jog stopped: obstacle ("));
  EXPECT_THAT(text, ::testing::HasSubstr("scene:table"));
  EXPECT_LT(toolZ(rig, last.q), toolZ(rig, kAboveTable) - 0.1);
}

// With the slowing band all but gone the tool still stops above the padding, braking
// jerk-limited: where braking would end is what both the taper and the invariant judge (a
// setpoint is taken only if braking from it ends clear), not where the tool is.
TEST(JogIntoTheTable, WithoutTheSlowingBandItStillBrakesAboveThePadding) {
  star::jogging::JogSettings s;
  s.slowdownClearance = s.selfSlowdownClearance = s.stopClearance * (1 + 1e-9);
  JogRig rig(true, s);
  ASSERT_TRUE(rig.start(kAboveTable)) << rig.status.message();
  const JogCommand down = startest::twist(JogCommand::Frame::Base, {0, 0, -1, 0, 0, 0});
  rig.run(400, [&](int) { return &down; });
  startest::expectWithinLimits(rig.records, kAboveTable, rig.limits(), rig.settings.period_s);
  bool braked = false;
  for (const auto& r : rig.records) {
    ASSERT_GE(r.clearance, 0.0);
    braked = braked || (r.step.state == JogState::Stopping && r.step.cause == JogCause::Obstacle);
  }
  EXPECT_TRUE(braked) << "it never braked for the table";
  EXPECT_EQ(rig.records.back().step.state, JogState::Stopped);
  EXPECT_LT(toolZ(rig, rig.records.back().q), toolZ(rig, kAboveTable) - 0.1);
}

TEST(JogIntoTheTable, AJogAwayIsAllowedAtOnce) {
  JogRig rig;
  ASSERT_TRUE(rig.start(kAboveTable)) << rig.status.message();
  const JogCommand down = startest::twist(JogCommand::Frame::Base, {0, 0, -1, 0, 0, 0});
  rig.run(400, [&](int) { return &down; });
  ASSERT_EQ(rig.records.back().step.cause, JogCause::Obstacle);
  const double before = toolZ(rig, rig.records.back().q);
  const double clearanceBefore = rig.records.back().clearance;
  rig.records.clear();
  const JogCommand up = startest::twist(JogCommand::Frame::Base, {0, 0, 1, 0, 0, 0});
  rig.run(2, [&](int) { return &up; });
  // The first step already moves up (a jerk-limited start: a little).
  EXPECT_EQ(rig.records[0].step.state, JogState::Moving);
  EXPECT_GT(toolZ(rig, rig.records[1].q), before);
  rig.run(50, [&](int) { return &up; });
  EXPECT_GT(rig.records.back().clearance, clearanceBefore);
}

TEST(JogIntoTheTable, AJogInTheToolFrameStopsToo) {
  JogRig rig;
  ASSERT_TRUE(rig.start(kAboveTable)) << rig.status.message();
  // The tool's z points down here: +z of the tool is down.
  const JogCommand forward = startest::twist(JogCommand::Frame::Tool, {0, 0, 1, 0, 0, 0});
  rig.run(400, [&](int) { return &forward; });
  startest::expectWithinLimits(rig.records, kAboveTable, rig.limits(), rig.settings.period_s);
  for (const auto& r : rig.records) ASSERT_GE(r.clearance, 0.0);
  EXPECT_EQ(rig.records.back().step.cause, JogCause::Obstacle);
  EXPECT_LT(toolZ(rig, rig.records.back().q), toolZ(rig, kAboveTable) - 0.1);
}

// The wrist straightens (q5 -> 0: joints 4 and 6 in line) as the tool pitches about its own y.
TEST(JogThroughAWristSingularity, TheSpeedDropsAndNoJointJumps) {
  JogRig rig;
  const std::vector<double> q0 = {0.2, 0.3, 1.0, 0.4, 0.6, -0.3};
  ASSERT_TRUE(rig.start(q0)) << rig.status.message();
  // The pitch that decreases q5, found from the Jacobian's column of joint 5 in the tool frame.
  star::ToolJacobian j;
  ASSERT_TRUE(rig.kinematics().computeJacobian(q0, j).ok());
  const JogCommand pitch =
      startest::twist(JogCommand::Frame::Base, {0, 0, 0, -j(3, 4), -j(4, 4), -j(5, 4)});
  rig.run(300, [&](int) { return &pitch; });
  startest::expectWithinLimits(rig.records, q0, rig.limits(), rig.settings.period_s);
  double fastest = 0, slowest = 1;
  bool singular = false;
  for (const auto& r : rig.records) {
    singular = singular || r.step.cause == JogCause::Singular;
    if (r.step.state == JogState::Moving) fastest = std::max(fastest, r.step.scale);
    if (r.step.state == JogState::Slowed) slowest = std::min(slowest, r.step.scale);
    ASSERT_LT(r.step.condition, rig.settings.singularStop * 1.5);
  }
  EXPECT_TRUE(singular);
  EXPECT_EQ(fastest, 1.0);
  EXPECT_LT(slowest, 0.2);
  EXPECT_EQ(rig.records.back().step.state, JogState::Stopped);
  EXPECT_EQ(rig.records.back().step.cause, JogCause::Singular);
  EXPECT_GT(std::fabs(rig.records.back().q[4]), 0.005) << "it reached the singularity";
}

// A straight line past the singular wrist: damped least squares keeps every joint within its
// velocity limit, with no jump, where the exact inverse would spin joints 4 and 6.
TEST(JogThroughAWristSingularity, ALinePastItKeepsEveryJointWithinItsLimits) {
  JogRig rig(false);
  const std::vector<double> q0 = {0.3, 0.4, 1.0, 0.5, 0.03, -0.5};
  ASSERT_TRUE(rig.start(q0)) << rig.status.message();
  const JogCommand sideways = startest::twist(JogCommand::Frame::Base, {0, 1, 0, 0, 0, 0});
  rig.run(150, [&](int) { return &sideways; });
  startest::expectWithinLimits(rig.records, q0, rig.limits(), rig.settings.period_s);
}

// Joint 1 at its fastest for a second, then no command: the arm rests within the deadman time
// plus the stopping time (the jerk-limited stop from that speed), and says why.
TEST(JogDeadman, NoCommandForTheDeadmanTimeStopsTheArm) {
  JogRig rig(false);
  const std::vector<double> q0 = {-1.5, 0.3, 1.2, 0, 1.6, 0};
  ASSERT_TRUE(rig.start(q0)) << rig.status.message();
  const JogCommand fast = startest::jointJog({10, 0, 0, 0, 0, 0});
  const int held = 100;
  const double dt = rig.settings.period_s;
  rig.run(
      400, [&](int) { return &fast; }, [&](int k) { return k < held ? 0.0 : (k - held + 1) * dt; });
  startest::expectWithinLimits(rig.records, q0, rig.limits(), dt);
  const double vmax = rig.limits().maxVelocity[0] * rig.settings.limitMargin;
  EXPECT_NEAR(rig.records[held - 1].qd[0], vmax, 1e-6) << "not at full speed when released";
  star::trajectory::JerkLimitedProfile stop;
  const star::trajectory::AxisLimits axis{
      vmax, rig.limits().maxAcceleration[0] * rig.settings.limitMargin,
      rig.limits().maxJerk[0] * rig.settings.limitMargin};
  ASSERT_TRUE(star::trajectory::JerkLimitedProfile::stopFrom(vmax, 0, axis, stop).ok());
  const double bound = rig.settings.deadman_s + stop.duration() + dt;
  int restAt = -1;
  for (size_t k = held; k < rig.records.size(); ++k)
    if (rig.records[k].step.state == JogState::Stopped) {
      restAt = static_cast<int>(k);
      break;
    }
  ASSERT_GE(restAt, 0) << "never at rest";
  EXPECT_LE((restAt - held + 1) * dt, bound);
  // And not before the deadman ran out.
  EXPECT_EQ(rig.records[held + 8].step.state, JogState::Moving);
  EXPECT_EQ(rig.records[restAt].step.cause, JogCause::Deadman);
  std::string text;
  rig.controller.describe(rig.records[restAt].step, text);
  EXPECT_EQ(text, "jog stopped: deadman (no jog command for 0.1 s)");
}

TEST(JogDeadman, JustWithinTheDeadmanTimeKeepsMovingJustBeyondStops) {
  JogRig rig(false);
  ASSERT_TRUE(rig.start({0, 0.3, 1.2, 0, 1.6, 0})) << rig.status.message();
  const JogCommand slow = startest::jointJog({0.2, 0, 0, 0, 0, 0});
  rig.run(
      50, [&](int) { return &slow; }, [&](int) { return rig.settings.deadman_s; });
  EXPECT_EQ(rig.records.back().step.state, JogState::Moving);
  rig.run(
      1, [&](int) { return &slow; }, [&](int) { return rig.settings.deadman_s + 1e-9; });
  EXPECT_EQ(rig.records.back().step.state, JogState::Stopping);
  EXPECT_EQ(rig.records.back().step.cause, JogCause::Deadman);
}

TEST(JogJointLimits, AJointJogSlowsAndStopsBeforeTheLimitAndBacksOutAtOnce) {
  JogRig rig(false);
  const std::vector<double> q0 = {0, 0.3, 1.2, 0, 1.6, 0};
  ASSERT_TRUE(rig.start(q0)) << rig.status.message();
  const JogCommand up = startest::jointJog({0, 0, 0, 0, 0, 3});
  rig.run(600, [&](int) { return &up; });
  startest::expectWithinLimits(rig.records, q0, rig.limits(), rig.settings.period_s);
  const double upper = rig.limits().upper[5];
  bool slowed = false;
  for (const auto& r : rig.records) {
    ASSERT_LE(r.q[5], upper - rig.settings.jointStop + 1e-9);
    slowed = slowed || (r.step.state == JogState::Slowed && r.step.cause == JogCause::JointLimit);
  }
  EXPECT_TRUE(slowed);
  const auto& last = rig.records.back();
  EXPECT_EQ(last.step.state, JogState::Stopped);
  EXPECT_EQ(last.step.cause, JogCause::JointLimit);
  EXPECT_EQ(last.step.joint, 5u);
  EXPECT_GT(last.q[5], upper - rig.settings.jointSlowdown) << "stopped far from the limit";
  std::string text;
  rig.controller.describe(last.step, text);
  EXPECT_EQ(text, "jog stopped: limit of joint 6");
  const JogCommand down = startest::jointJog({0, 0, 0, 0, 0, -3});
  rig.run(1, [&](int) { return &down; });
  EXPECT_EQ(rig.records.back().step.state, JogState::Moving);
  EXPECT_LT(rig.records.back().qd[5], 0.0);
}

TEST(JogCommands, ABadCommandBrakesAndSaysWhy) {
  JogRig rig(false);
  ASSERT_TRUE(rig.start({0, 0.3, 1.2, 0, 1.6, 0})) << rig.status.message();
  const JogCommand go = startest::jointJog({0.5, 0, 0, 0, 0, 0});
  rig.run(30, [&](int) { return &go; });
  JogCommand bad = go;
  bad.velocities[2] = std::numeric_limits<double>::quiet_NaN();
  rig.run(1, [&](int) { return &bad; });
  const auto& r = rig.records.back();
  EXPECT_EQ(r.step.state, JogState::Stopping);
  EXPECT_EQ(r.step.cause, JogCause::Refused);
  std::string text;
  rig.controller.describe(r.step, text);
  EXPECT_EQ(text, "jog stopping: the jog command was refused (velocities[2] is not finite (nan))");
  for (double v : r.q) EXPECT_TRUE(std::isfinite(v));
}

TEST(JogCommands, AStopBrakesWhateverIsCommanded) {
  JogRig rig(false);
  ASSERT_TRUE(rig.start({0, 0.3, 1.2, 0, 1.6, 0})) << rig.status.message();
  const JogCommand go = startest::jointJog({0.5, 0, 0, 0, 0, 0});
  rig.run(50, [&](int) { return &go; });
  int k = 0;
  while (!rig.controller.atRest() && k++ < 200) rig.controller.stop();
  EXPECT_LT(k, 200);
  EXPECT_EQ(rig.controller.stop().state, JogState::Stopped);
}

TEST(JogConfigure, RefusesLimitsWithoutJerkAndBadSettings) {
  JogRig rig(false);
  ASSERT_TRUE(rig.start({0, 0.3, 1.2, 0, 1.6, 0})) << rig.status.message();
  star::jogging::JogController c;
  star::JointLimits noJerk = rig.limits();
  noJerk.maxJerk.clear();
  EXPECT_THAT(c.configure({}, noJerk, rig.kinematics(), nullptr).message(),
              ::testing::HasSubstr("jerk"));
  star::jogging::JogSettings s;
  s.singularStop = s.singularSlowdown;  // just not above: refused
  EXPECT_THAT(c.configure(s, rig.limits(), rig.kinematics(), nullptr).message(),
              ::testing::HasSubstr("JogSingularSlowdown (40) must be below JogSingularStop (40)"));
  s.singularStop = s.singularSlowdown * (1 + 1e-12);  // just above: taken
  EXPECT_TRUE(c.configure(s, rig.limits(), rig.kinematics(), nullptr).ok());
  EXPECT_FALSE(c.start({0, 0, 5, 0, 0, 0}).ok());
}

TEST(JogCommandCheck, SpeedSizeAndFinitenessAtTheirEdges) {
  using star::manipulation_msgs::checkJogCommand;
  using Code = star::manipulation_msgs::JogCommandCheck::Code;
  JogCommand c = startest::jointJog({0, 0, 0, 0, 0, 0});
  c.speed = 1;
  EXPECT_TRUE(checkJogCommand(c, 6).ok());
  c.speed = std::nextafter(1.0, 2.0);
  EXPECT_EQ(checkJogCommand(c, 6).code, Code::SpeedOutOfRange);
  c.speed = std::numeric_limits<double>::denorm_min();
  EXPECT_TRUE(checkJogCommand(c, 6).ok());
  c.speed = 0;
  EXPECT_EQ(star::manipulation_msgs::describe(checkJogCommand(c, 6)), "speed 0 is outside (0, 1]");
  c.speed = 1;
  c.velocities.pop_back();
  EXPECT_EQ(star::manipulation_msgs::describe(checkJogCommand(c, 6)),
            "5 velocities for a 6-joint arm");
  JogCommand t = startest::twist(JogCommand::Frame::Tool, {0, 0, 0, 0, 0, 0});
  EXPECT_TRUE(checkJogCommand(t, 6).ok());
  t.twist[4] = INFINITY;
  EXPECT_EQ(star::manipulation_msgs::describe(checkJogCommand(t, 6)),
            "twist[4] is not finite (inf)");
  t.twist[4] = 0;
  t.velocities = {0};
  EXPECT_EQ(checkJogCommand(t, 6).code, Code::WrongSize);
  t.velocities.clear();
  // A joint jog with a twist beside its velocities (a ROS or DDS sender can send both): refused,
  // not the twist ignored; the smallest non-zero twist is enough.
  JogCommand both = startest::jointJog({0.1, 0, 0, 0, 0, 0});
  both.twist[2] = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(checkJogCommand(both, 6).code, Code::TwistWithJoints);
  both.twist[2] = 0.1;
  EXPECT_EQ(star::manipulation_msgs::describe(checkJogCommand(both, 6)),
            "twist[2] is 0.1 with the joint frame (a joint jog gives its velocities only)");
  both.twist[2] = 0;
  EXPECT_TRUE(checkJogCommand(both, 6).ok());
  t.frame = static_cast<JogCommand::Frame>(7);
  EXPECT_EQ(star::manipulation_msgs::describe(checkJogCommand(t, 6)),
            "frame 7 is none of joint (0), base (1), tool (2)");
}

// The tool's twist at each setpoint (the Jacobian times the joint velocities): what the tool
// does, where the command only says what it should.
struct ToolMotion {
  double maxSpeed = 0, maxAngularSpeed = 0;
  double maxOffLine = 0;  // m: the tool point's largest distance from the commanded line
  double maxTurn = 0;     // rad: the tool's orientation from the start's
};

Eigen::Vector3d toVector(const star::Transform3D& t) {
  return {t.position()[0], t.position()[1], t.position()[2]};
}

ToolMotion toolMotion(JogRig& rig, const std::vector<double>& q0, const Eigen::Vector3d& dir,
                      size_t from = 0) {
  ToolMotion m;
  star::Transform3D t0, t;
  EXPECT_TRUE(rig.kinematics().computeDirectKinematics(q0, t0).ok());
  star::ToolJacobian jac;
  jac.reset(q0.size());
  Eigen::Matrix3d r0, r1;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) r0(a, b) = t0.r(a, b);
  for (size_t k = from; k < rig.records.size(); ++k) {
    const startest::JogRecord& r = rig.records[k];
    EXPECT_TRUE(rig.kinematics().computeDirectKinematics(r.q, t).ok());
    EXPECT_TRUE(rig.kinematics().computeJacobian(r.q, jac).ok());
    Eigen::Matrix<double, 6, 1> twist = Eigen::Matrix<double, 6, 1>::Zero();
    for (size_t j = 0; j < q0.size(); ++j)
      for (size_t row = 0; row < 6; ++row)
        twist(static_cast<Eigen::Index>(row)) += jac(row, j) * r.qd[j];
    m.maxSpeed = std::max(m.maxSpeed, twist.head<3>().norm());
    m.maxAngularSpeed = std::max(m.maxAngularSpeed, twist.tail<3>().norm());
    const Eigen::Vector3d d = toVector(t) - toVector(t0);
    m.maxOffLine = std::max(m.maxOffLine, (d - d.dot(dir) * dir).norm());
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) r1(a, b) = t.r(a, b);
    m.maxTurn = std::max(m.maxTurn, Eigen::AngleAxisd(r0.transpose() * r1).angle());
  }
  return m;
}

// The ready pose, the deployment's start.
const std::vector<double> kReady = {0, 0.3, 1.3, 0, 1.5415927, 0};

// The joints ramp together, along one profile of the twist's speed, so the tool goes straight
// and keeps to JogMaxToolSpeed while the velocities ramp up (the start) and down (the deadman's
// run-down), and the drift of integrating the Jacobian is pulled back onto the line. When each
// joint ramped in its own time, a base -x jog from here reached 0.317 m/s at the tool for three
// periods and dipped 2.1 cm; a deadman stop that braked every joint its own way left the line
// by 1.7 cm; without the pull back it drifted 1.3 mm over 22 cm. Held until at full speed, so
// that the cap is met at its edge, not only from below. (+x from here runs into the stretched
// arm's singularity: JogThroughAWristSingularity and the guards cover slowing there.)
TEST(JogRamps, ALinearJogKeepsTheToolOnItsLineAndUnderTheCapWhileTheJointsRamp) {
  for (const Eigen::Vector3d& dir :
       {Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, -1, 0),
        Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1)}) {
    JogRig rig(false);
    ASSERT_TRUE(rig.start(kReady)) << rig.status.message();
    const JogCommand jog =
        startest::twist(JogCommand::Frame::Base, {dir(0), dir(1), dir(2), 0, 0, 0});
    rig.run(90, [&](int) { return &jog; });
    rig.run(150, [&](int) { return nullptr; });
    SCOPED_TRACE("direction " + std::to_string(dir(0)) + " " + std::to_string(dir(1)) + " " +
                 std::to_string(dir(2)));
    EXPECT_TRUE(rig.controller.atRest());
    EXPECT_EQ(rig.records.back().step.cause, JogCause::Deadman);
    startest::expectWithinLimits(rig.records, kReady, rig.limits(), rig.settings.period_s);
    const ToolMotion m = toolMotion(rig, kReady, dir);
    EXPECT_GT(m.maxSpeed, 0.99 * rig.settings.maxToolSpeed) << "never at full speed";
    // The correction back onto the line rides on the cap: 0.4 mm/s was seen.
    EXPECT_LE(m.maxSpeed, 1.005 * rig.settings.maxToolSpeed);
    EXPECT_LT(m.maxOffLine, 0.5e-3);
    EXPECT_LT(m.maxTurn, 1e-3);
  }
}

// A key let go (a zero twist, as the page sends) runs the twist down on the line too.
TEST(JogRamps, AReleasedKeyRunsTheTwistDownOnItsLine) {
  JogRig rig(false);
  ASSERT_TRUE(rig.start(kReady)) << rig.status.message();
  const JogCommand jog = startest::twist(JogCommand::Frame::Base, {0, 1, 0, 0, 0, 0});
  const JogCommand released = startest::twist(JogCommand::Frame::Base, {0, 0, 0, 0, 0, 0});
  rig.run(60, [&](int) { return &jog; });
  rig.run(120, [&](int) { return &released; });
  EXPECT_TRUE(rig.controller.atRest());
  EXPECT_EQ(rig.records.back().step.cause, JogCause::None);
  EXPECT_EQ(rig.records[61].step.state, JogState::Stopping);
  startest::expectWithinLimits(rig.records, kReady, rig.limits(), rig.settings.period_s);
  const ToolMotion m = toolMotion(rig, kReady, Eigen::Vector3d(0, 1, 0));
  EXPECT_LT(m.maxOffLine, 0.5e-3);
  EXPECT_LE(m.maxSpeed, 1.005 * rig.settings.maxToolSpeed);
}

// From +x to +y without a stop: the velocity turns along a straight line between the two, so
// the tool's speed stays under the cap throughout, and every joint within its limits.
TEST(JogRamps, ATurnFromOneAxisToAnotherStaysUnderTheCap) {
  JogRig rig(false);
  ASSERT_TRUE(rig.start(kReady)) << rig.status.message();
  const JogCommand x = startest::twist(JogCommand::Frame::Base, {1, 0, 0, 0, 0, 0});
  const JogCommand y = startest::twist(JogCommand::Frame::Base, {0, 1, 0, 0, 0, 0});
  rig.run(90, [&](int) { return &x; });
  rig.run(90, [&](int) { return &y; });
  rig.run(150, [&](int) { return nullptr; });
  EXPECT_TRUE(rig.controller.atRest());
  startest::expectWithinLimits(rig.records, kReady, rig.limits(), rig.settings.period_s);
  EXPECT_LE(toolMotion(rig, kReady, Eigen::Vector3d(1, 0, 0)).maxSpeed,
            1.005 * rig.settings.maxToolSpeed);
}

// A twist far beyond the cap, up to where its square is no longer a double, moves at the cap
// in its direction (its norm once overflowed, and the cap scaled it to nothing).
TEST(JogRamps, AHugeTwistMovesAtTheCap) {
  for (const double huge : {10.0, 1e160, 1e300}) {
    JogRig rig(false);
    ASSERT_TRUE(rig.start(kReady)) << rig.status.message();
    const JogCommand jog = startest::twist(JogCommand::Frame::Base, {0, 0, huge, 0, 0, 0});
    rig.run(90, [&](int) { return &jog; });
    const ToolMotion m = toolMotion(rig, kReady, Eigen::Vector3d(0, 0, 1));
    EXPECT_GT(m.maxSpeed, 0.99 * rig.settings.maxToolSpeed) << huge;
    EXPECT_LE(m.maxSpeed, 1.005 * rig.settings.maxToolSpeed) << huge;
    EXPECT_LT(m.maxOffLine, 0.5e-3) << huge;
  }
}

// A rotation about the tool's axis keeps to JogMaxToolAngularSpeed (it reached 0.57 rad/s for
// 0.5 when the joints ramped one by one) and the tool point where it is; a joint jog keeps the
// ratio of its joints' velocities at every setpoint, ramps included.
TEST(JogRamps, ARotationAndAJointJogKeepTheirCapsAndTheirDirection) {
  {
    JogRig rig(false);
    ASSERT_TRUE(rig.start(kReady)) << rig.status.message();
    const JogCommand jog = startest::twist(JogCommand::Frame::Tool, {0, 0, 0, 0, 0, 1});
    rig.run(90, [&](int) { return &jog; });
    rig.run(150, [&](int) { return nullptr; });
    EXPECT_TRUE(rig.controller.atRest());
    const ToolMotion m = toolMotion(rig, kReady, Eigen::Vector3d(0, 0, 1));
    EXPECT_GT(m.maxAngularSpeed, 0.99 * rig.settings.maxToolAngularSpeed);
    EXPECT_LE(m.maxAngularSpeed, 1.005 * rig.settings.maxToolAngularSpeed);
    EXPECT_LT(m.maxSpeed, 1e-3);
  }
  {
    JogRig rig(false);
    ASSERT_TRUE(rig.start(kReady)) << rig.status.message();
    const std::vector<double> asked = {1, -1, 1, 0, 1, 1};
    const JogCommand jog = startest::jointJog(asked);
    rig.run(80, [&](int) { return &jog; });
    rig.run(100, [&](int) { return nullptr; });
    EXPECT_TRUE(rig.controller.atRest());
    for (size_t k = 0; k < rig.records.size(); ++k) {
      const startest::JogRecord& r = rig.records[k];
      for (size_t j = 1; j < 6; ++j)
        ASSERT_NEAR(r.qd[j], asked[j] * r.qd[0], 1e-9) << "setpoint " << k << " joint " << j + 1;
    }
  }
}

}  // namespace
