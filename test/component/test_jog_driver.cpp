// Jogging through ArmDriver as deployed (its cfg, the simulated arm and clock): the jog commands
// on jog_command, the setpoints it sends and the joints it measures, every guard of the driver
// on every jog setpoint (docs/jogging.md, "In the driver").
#include <cmath>

#include "DriverRig.hpp"
#include "JogDriverRig.hpp"
#include "star/manipulation_msgs/DriverCommands.hpp"
#include "star/manipulation_msgs/JogCommand.hpp"
#include "star/trajectory/JerkLimitedProfile.hpp"

namespace {

using namespace startest;
using star::manipulation_msgs::JogCommand;
using ::testing::HasSubstr;

// The tool pointing down 0.245 m above the table.
const char* kAboveTable = "ArmDriver.ArmInterface.InitialJointPositions=0 0.3 1.2 0 1.6415927 0";

using JogRig = WithJog<DriverRig>;
const auto twist = [](JogCommand::Frame f, std::array<double, 6> t) {
  JogCommand c = JogCommand::ofTwist(f, t);
  c.source = "test";
  return c;
};

// Jog settings that contradict each other are a cfg error at configure time, naming both
// properties and their values, before the arm is connected (startHook) and so before anything
// can move; just inside the bound is taken.
TEST(JogDriver, ContradictingJogSettingsAreRefusedAtConfigureTimeByName) {
  const std::string stop = "ArmDriver.JointControlActivity.JogSingularStop=";
  JogRig equal;  // JogSingularSlowdown is 40
  EXPECT_THAT(equal.configure({stop + "40"}).message(),
              HasSubstr("JogSingularSlowdown (40) must be below JogSingularStop (40)"));
  JogRig inside;
  EXPECT_TRUE(inside.configure({stop + "40.000001"}).ok());
  JogRig clearance;
  EXPECT_THAT(
      clearance.configure({"ArmDriver.JointControlActivity.JogSelfSlowdownClearance=0.06"})
          .message(),
      HasSubstr("JogSelfSlowdownClearance (0.06) must be at most JogSlowdownClearance (0.05)"));
}

TEST(JogDriver, IntoTheTableAtFullSpeedStopsAboveThePaddingWithinEveryLimit) {
  JogRig rig;
  ASSERT_TRUE(rig.configure({kAboveTable}).ok());
  ASSERT_TRUE(rig.start().ok());
  rig.hold(twist(JogCommand::Frame::Base, {0, 0, -1, 0, 0, 0}), 3);
  ASSERT_EQ(rig.driver->state(), star::State::Running) << rig.lastReason();
  expectWithinLimits(rig.measured, jogLimits());
  auto col = loadCollision();
  ASSERT_TRUE(col.status.ok());
  for (const JointState& s : rig.measured)
    ASSERT_GE(col.c->checkConfiguration(s.positions, star::CollisionQuery::Clearance).clearance,
              0.0);
  EXPECT_THAT(rig.lastReason(), HasSubstr("obstacle"));
  EXPECT_LT(jogToolZ(rig.measured.back().positions), 0.1);
}

// The wrist straightens (q5 towards 0) as the tool pitches: the jog slows, says why, and stops
// short of the singularity, every joint within its limits, no jump.
TEST(JogDriver, ThroughAWristSingularityTheSpeedDropsAndNoJointJumps) {
  JogRig rig;
  ASSERT_TRUE(
      rig.configure({"ArmDriver.ArmInterface.InitialJointPositions=0.2 0.3 1.0 0.4 0.6 -0.3"})
          .ok());
  ASSERT_TRUE(rig.start().ok());
  star::ToolJacobian j;
  ASSERT_TRUE(jogKinematics().k->computeJacobian({0.2, 0.3, 1.0, 0.4, 0.6, -0.3}, j).ok());
  rig.hold(twist(JogCommand::Frame::Base, {0, 0, 0, -j(3, 4), -j(4, 4), -j(5, 4)}), 3);
  ASSERT_EQ(rig.driver->state(), star::State::Running) << rig.lastReason();
  expectWithinLimits(rig.measured, jogLimits());
  bool slowed = false;
  for (const ArmStatus& s : rig.statuses)
    slowed = slowed || s.reason.find("jog slowed") != std::string::npos;
  EXPECT_TRUE(slowed);
  EXPECT_THAT(rig.lastReason(), HasSubstr("singularity"));
  EXPECT_GT(rig.measured.back().positions[4], 0.05) << "it reached the singularity";
  EXPECT_LT(rig.measured.back().positions[4], 0.3) << "it stopped far from it";
}

TEST(JogDriver, NoCommandForTheDeadmanTimeStopsTheArm) {
  JogRig rig;
  ASSERT_TRUE(rig.configure({}).ok());
  ASSERT_TRUE(rig.start().ok());
  JogCommand fast;
  fast.velocities = {10, 0, 0, 0, 0, 0};
  rig.hold(fast, 1);
  const double lastCommand = star::toSeconds(rig.clock.now()) - 0.02;
  rig.step(1.5);
  const double vmax = jogLimits().maxVelocity[0] * 0.8;
  EXPECT_GT(std::fabs(rig.measured[rig.measured.size() - 160].velocities[0]), 0.9 * vmax)
      << "not at full speed when released";
  star::trajectory::JerkLimitedProfile stop;
  ASSERT_TRUE(
      star::trajectory::JerkLimitedProfile::stopFrom(
          vmax, 0, {vmax, jogLimits().maxAcceleration[0] * 0.8, jogLimits().maxJerk[0] * 0.8}, stop)
          .ok());
  const int rest = restingFrom(rig.setpoints);
  ASSERT_GE(rest, 0) << "still commanding motion";
  // At rest within the deadman time and the stop, and a period for the command's way.
  EXPECT_LE(rig.setpoints[rest].stamp - lastCommand, 0.1 + stop.duration() + 0.01 + 1e-9);
  EXPECT_GT(rig.setpoints[rest].stamp - lastCommand, 0.1) << "stopped before the deadman time";
  EXPECT_LT(std::fabs(rig.measured.back().velocities[0]), 1e-3);
  EXPECT_THAT(rig.lastReason(), HasSubstr("deadman"));
}

TEST(JogDriver, AJogWhileATrajectoryRunsIsRefusedAndTheTrajectoryGoesOn) {
  JogRig rig;
  ASSERT_TRUE(rig.configure({}).ok());
  ASSERT_TRUE(rig.start().ok());
  const uint64_t id = rig.send(star::Transform3D::fromXYZRPY(0.30, 0.20, 0.25, M_PI, 0, M_PI));
  rig.step(0.3);
  rig.hold(twist(JogCommand::Frame::Base, {0, 0, 0.1, 0, 0, 0}), 0.2);
  bool refused = false;
  for (const ArmStatus& s : rig.statuses)
    refused = refused || s.reason.find("jog refused") != std::string::npos;
  EXPECT_TRUE(refused);
  const auto done = rig.waitFor(id);
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->state, ArmStatus::State::Done) << done->reason;
}

TEST(JogDriver, ATrajectoryWhileJoggingIsRefusedAndAStopEndsTheJog) {
  JogRig rig;
  ASSERT_TRUE(rig.configure({}).ok());
  ASSERT_TRUE(rig.start().ok());
  JogCommand slow;
  slow.velocities = {0.3, 0, 0, 0, 0, 0};
  rig.hold(slow, 0.3);
  const uint64_t id = rig.send(star::Transform3D::fromXYZRPY(0.30, 0.20, 0.25, M_PI, 0, M_PI));
  rig.hold(slow, 0.2);
  bool refused = false;
  for (const ArmStatus& s : rig.statuses)
    refused = refused || (s.command_id == id && s.state == ArmStatus::State::Error &&
                          s.reason.find("jog") != std::string::npos);
  EXPECT_TRUE(refused);
  star::VPublisher<star::manipulation_msgs::StopCommand> stopOut{"test_stop"};
  stopOut.bind("stop", "inprocess");
  stopOut.setPath("test.stop");
  ASSERT_TRUE(rig.runtime.inProcess().connect(stopOut).ok());
  stopOut.write({"test", 0});
  // Held on through the Stop: the arm brakes and stays (the button must be pressed again).
  rig.setpoints.clear();
  rig.hold(slow, 0.5);
  const int rest = restingFrom(rig.setpoints);
  ASSERT_GE(rest, 0);
  EXPECT_LT(rig.setpoints[rest].stamp - rig.setpoints.front().stamp, 0.3);
  EXPECT_TRUE(rig.said("stopped"));
  // Held on after the brake, it says why nothing moves.
  EXPECT_EQ(rig.statuses.back().reason,
            "jog refused: it was held through a Stop or a refusal: let it go, then jog again");
  // Released, then pressed again: it moves.
  rig.step(0.3);
  rig.setpoints.clear();
  rig.hold(slow, 0.2);
  ASSERT_FALSE(rig.setpoints.empty());
  EXPECT_GT(rig.setpoints.back().velocities[0], 0.0);
  rig.runtime.inProcess().disconnect(stopOut);
}

}  // namespace
