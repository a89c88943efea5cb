// The jog's guards (`// guard: jog-...` in JointControlActivity.cpp and JogController.cpp): each
// triggered on purpose through the driver as deployed, its effect on the arm checked, at the
// bound's edge where the guard has one, so that scripts/mutation-test.sh sees a test fail
// without it and with it loosened (docs/testing.md).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "JogDriverRig.hpp"
#include "SafetyRig.hpp"
#include "star/manipulation_msgs/DriverCommands.hpp"
#include "star/trajectory/JerkLimitedProfile.hpp"

namespace {

using namespace startest;
using star::manipulation_msgs::JogCommand;
using ::testing::HasSubstr;
using State = ArmStatus::State;
using JogSafetyRig = WithJog<SafetyRig>;

const std::vector<double> kReady = {0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0};
// The tool pointing down 0.245 m above the table.
const char* kAboveTable = "ArmDriver.ArmInterface.InitialJointPositions=0 0.3 1.2 0 1.6415927 0";
constexpr double kStopClearance = 0.005;  // JogStopClearance's default (m)
constexpr double kSingularStop = 80;      // JogSingularStop's default

struct StartedJog {
  JogSafetyRig rig;
  explicit StartedJog(const std::vector<std::string>& sets = {}) {
    const star::Status c = rig.configure(sets);
    EXPECT_TRUE(c.ok()) << c.message();
    if (c) {
      EXPECT_TRUE(rig.start().ok());
    }
  }
};

JogCommand jointJog(std::vector<double> v) { return JogCommand::ofJoints(std::move(v)); }
JogCommand baseTwist(std::array<double, 6> t) {
  return JogCommand::ofTwist(JogCommand::Frame::Base, t);
}

// The driver runs on, nothing faulted: a refusal or a stop of a jog is never an error.
void expectNoFault(JogSafetyRig& rig) {
  EXPECT_EQ(rig.driver->state(), star::State::Running) << rig.lastReason();
  for (const ArmStatus& s : rig.statuses) EXPECT_NE(s.state, State::Error) << s.reason;
  EXPECT_EQ(rig.counts().stops, 0u) << "the arm's own stop was called: a fault";
}

// A Stop wins over the jogs issued before it or within the period after it (two senders' order
// on two connections is not known closer than that), whenever they arrive: none of them moves
// the arm; one issued just past that moves it.
TEST(JogGuards, AStopWinsOverTheJogsIssuedBeforeItOrWithinAPeriodAfterIt) {
  StartedJog s;
  JogSafetyRig& rig = s.rig;
  star::VPublisher<star::manipulation_msgs::StopCommand> stopOut{"test_stop"};
  stopOut.bind("stop", "inprocess");
  stopOut.setPath("test.stop");
  ASSERT_TRUE(rig.runtime.inProcess().connect(stopOut).ok());
  rig.step(1.0);  // a stamp 0.05 s before the stop must be > 0 (0: "unstamped", read as now)
  const double stopAt = star::toSeconds(rig.clock.now());
  stopOut.write({"test", stopAt});
  rig.step(0.05);
  for (double issued : {stopAt - 0.05, stopAt + 0.005, stopAt + 0.01}) {
    JogCommand late = jointJog({0.5, 0, 0, 0, 0, 0});
    late.issued_at = issued;  // on its way while the stop was sent, arriving after it
    rig.setpoints.clear();
    rig.hold(late, 0.3);
    rig.step(0.2);
    EXPECT_TRUE(rig.setpoints.empty())
        << "a jog issued " << issued - stopAt << " s after the stop moved";
  }
  JogCommand after = jointJog({0.5, 0, 0, 0, 0, 0});
  after.issued_at = stopAt + 0.0101;
  rig.hold(after, 0.3);
  ASSERT_FALSE(rig.setpoints.empty()) << "a jog issued after the stop's period did not move";
  EXPECT_GT(rig.setpoints.back().velocities[0], 0.0);
  rig.runtime.inProcess().disconnect(stopOut);
}

// A jog that comes while a trajectory runs is refused with its reason and the trajectory runs
// exactly as planned, to its goal; the jog does not start after it either (it has stopped).
TEST(JogGuards, AJogWhileATrajectoryRunsIsRefusedAndTheTrajectoryRunsAsPlanned) {
  StartedJog s;
  JogSafetyRig& rig = s.rig;
  const uint64_t id = rig.publish(smoothMove(kReady, 0, 0.3, 1.5));
  rig.step(0.3);
  rig.hold(jointJog({-1, 0, 0, 0, 0, 0}), 0.6);
  EXPECT_TRUE(rig.said("jog refused: a trajectory runs")) << rig.lastReason();
  const auto done = rig.waitForStatus(id);
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->state, State::Done) << done->reason;
  rig.step(0.5);
  // Every setpoint on the trajectory's way: joint 1 only ever forwards, the others still.
  for (size_t k = 1; k < rig.setpoints.size(); ++k) {
    EXPECT_GE(rig.setpoints[k].positions[0], rig.setpoints[k - 1].positions[0] - 1e-12) << k;
    for (size_t j = 1; j < 6; ++j) EXPECT_EQ(rig.setpoints[k].positions[j], kReady[j]);
  }
  EXPECT_NEAR(rig.measured.back().positions[0], 0.3, 1e-3);
}

// A jog held all through a trajectory does not start by itself when the trajectory is done (a
// pendant's key held since before): it says why, and moves once let go for the deadman time and
// pressed again.
TEST(JogGuards, AJogHeldThroughATrajectoryDoesNotStartWhenItEnds) {
  StartedJog s;
  JogSafetyRig& rig = s.rig;
  const uint64_t id = rig.publish(smoothMove(kReady, 0, 0.3, 1.0));
  rig.step(0.2);
  const JogCommand back = jointJog({-0.5, 0, 0, 0, 0, 0});
  const auto done = [&] {
    return std::any_of(rig.statuses.begin(), rig.statuses.end(), [&](const ArmStatus& st) {
      return st.command_id == id && st.state == State::Done;
    });
  };
  for (int k = 0; k < 200 && !done(); ++k) rig.hold(back, 0.02);
  ASSERT_TRUE(done()) << rig.lastReason();
  const size_t ended = rig.setpoints.size();
  rig.hold(back, 0.5);  // still held after the end
  for (size_t k = ended; k < rig.setpoints.size(); ++k)
    for (double v : rig.setpoints[k].velocities) ASSERT_EQ(v, 0.0) << "setpoint " << k;
  EXPECT_TRUE(rig.said("jog refused: it was held through a Stop or a refusal")) << rig.lastReason();
  expectNoFault(rig);
  rig.step(0.2);  // let go for longer than the deadman time, then pressed again
  rig.hold(back, 0.3);
  ASSERT_FALSE(rig.setpoints.empty());
  EXPECT_LT(rig.setpoints.back().velocities[0], 0.0) << "pressed again, it did not move";
}

// A trajectory that comes while a jog moves is refused with its reason; the jog goes on.
TEST(JogGuards, ATrajectoryWhileAJogMovesIsRefusedAndTheJogGoesOn) {
  StartedJog s;
  JogSafetyRig& rig = s.rig;
  const JogCommand slow = jointJog({0.3, 0, 0, 0, 0, 0});
  rig.hold(slow, 0.4);
  const uint64_t id = rig.publish(smoothMove(rig.measured.back().positions, 1, 0.2, 1.0));
  rig.hold(slow, 0.4);
  bool refused = false;
  for (const ArmStatus& st : rig.statuses)
    refused = refused || (st.command_id == id && st.state == State::Error &&
                          st.reason.find("a jog moves the arm") != std::string::npos);
  EXPECT_TRUE(refused) << rig.lastReason();
  expectWithinLimits(rig.measured, jogLimits());
  // Still jogging joint 1 at its speed, joint 2 never moved by the trajectory.
  EXPECT_NEAR(rig.setpoints.back().velocities[0], 0.3, 1e-6);
  for (const JointState& c : rig.setpoints) EXPECT_EQ(c.positions[1], kReady[1]);
}

// No jog command for the deadman time (0.1 s): from full speed the arm is at rest within the
// deadman time, its jerk-limited stop and one period, and not before the deadman time.
TEST(JogGuards, NoJogForTheDeadmanTimeStopsTheArmWithinItAndTheStop) {
  StartedJog s;
  JogSafetyRig& rig = s.rig;
  rig.hold(jointJog({10, 0, 0, 0, 0, 0}), 1);
  const double lastCommand = star::toSeconds(rig.clock.now()) - 0.02;
  rig.setpoints.clear();
  rig.step(1.0);
  const star::JointLimits& l = jogLimits();
  const double vmax = l.maxVelocity[0] * 0.8;
  star::trajectory::JerkLimitedProfile stop;
  ASSERT_TRUE(star::trajectory::JerkLimitedProfile::stopFrom(
                  vmax, 0, {vmax, l.maxAcceleration[0] * 0.8, l.maxJerk[0] * 0.8}, stop)
                  .ok());
  const int rest = restingFrom(rig.setpoints);
  ASSERT_GE(rest, 0) << "still commanding motion a second after the last jog";
  const double took = rig.setpoints[static_cast<size_t>(rest)].stamp - lastCommand;
  EXPECT_LE(took, 0.1 + stop.duration() + 0.01 + 1e-9);
  EXPECT_GT(took, 0.1) << "stopped before the deadman time";
  EXPECT_THAT(rig.lastReason(), HasSubstr("deadman"));
  expectNoFault(rig);
}

// A jog with a NaN velocity, one with a NaN twist and one with 5 velocities for 6 joints: each
// brakes the jog that moves (jerk-limited, within every limit), says why, and faults nothing.
TEST(JogGuards, AJogWithANaNOrTheWrongSizeBrakesWithItsReason) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  JogCommand twistNaN = baseTwist({0, 0, nan, 0, 0, 0});
  const std::vector<std::pair<JogCommand, std::string>> cases = {
      {jointJog({0.5, nan, 0, 0, 0, 0}), "velocities[1] is not finite (nan)"},
      {twistNaN, "twist[2] is not finite (nan)"},
      {jointJog({0.5, 0, 0, 0, 0}), "5 velocities for a 6-joint arm"},
  };
  for (const auto& [bad, why] : cases) {
    StartedJog s;
    JogSafetyRig& rig = s.rig;
    rig.hold(jointJog({0.5, 0, 0, 0, 0, 0}), 0.5);
    rig.setpoints.clear();
    rig.hold(bad, 0.6);
    EXPECT_TRUE(rig.said(why)) << why << "; the last: " << rig.lastReason();
    const int rest = restingFrom(rig.setpoints);
    EXPECT_GE(rest, 0) << why << ": still moving";
    for (const JointState& c : rig.setpoints)
      for (double q : c.positions) ASSERT_TRUE(std::isfinite(q)) << why;
    expectWithinLimits(rig.measured, jogLimits());
    expectNoFault(rig);
  }
}

// Into the table at full speed with the slowing band all but gone (5.5 mm for a 5 mm stop):
// only the invariant (a setpoint is taken only if braking from it ends clear) keeps the tool
// JogStopClearance above the padded table.
TEST(JogGuards, IntoTheTableWithoutTheSlowingBandTheToolStopsAtTheStopClearance) {
  StartedJog s({kAboveTable, "ArmDriver.JointControlActivity.JogSlowdownClearance=0.0055",
                "ArmDriver.JointControlActivity.JogSelfSlowdownClearance=0.0055"});
  JogSafetyRig& rig = s.rig;
  rig.hold(baseTwist({0, 0, -1, 0, 0, 0}), 2);
  expectNoFault(rig);
  auto col = loadCollision();
  ASSERT_TRUE(col.status.ok());
  double lowest = INFINITY;
  for (const JointState& m : rig.measured)
    lowest = std::min(
        lowest, col.c->checkConfiguration(m.positions, star::CollisionQuery::Clearance).clearance);
  const double end =
      col.c->checkConfiguration(rig.measured.back().positions, star::CollisionQuery::Clearance)
          .clearance;
  // Not exactly: the brake between the two points checked (the setpoint, the rest) may dip a
  // little. The joints brake together, along a straight line in joint space that bends in the
  // tool's space: the setpoints dipped 86 um below, the arm tracking them 27 um more (8 um when
  // each joint braked on its own). The padding (1 cm) is outside this margin.
  EXPECT_GE(lowest, kStopClearance - 2e-4);
  EXPECT_LT(end, kStopClearance + 0.002) << "it stopped far above the table";
  EXPECT_THAT(rig.lastReason(), HasSubstr("obstacle"));
}

double conditionNumber(const std::vector<double>& q) {
  star::ToolJacobian j;
  EXPECT_TRUE(jogKinematics().k->computeJacobian(q, j).ok());
  Eigen::MatrixXd m(6, 6);
  for (size_t r = 0; r < 6; ++r)
    for (size_t c = 0; c < 6; ++c)
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = j(r, c);
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(m).singularValues();
  return sv(0) / sv(sv.size() - 1);
}

// The wrist straightens (q5 towards 0) as the tool pitches, with the slowing band all but gone
// (from 79 for a stop at 80): only the invariant keeps the arm's rest short of condition 80.
TEST(JogGuards, ThroughAWristSingularityWithoutTheSlowingBandItStopsAtTheStopThreshold) {
  StartedJog s({"ArmDriver.ArmInterface.InitialJointPositions=0.2 0.3 1.0 0.4 0.6 -0.3",
                "ArmDriver.JointControlActivity.JogSingularSlowdown=79"});
  JogSafetyRig& rig = s.rig;
  star::ToolJacobian j;
  ASSERT_TRUE(jogKinematics().k->computeJacobian({0.2, 0.3, 1.0, 0.4, 0.6, -0.3}, j).ok());
  rig.hold(baseTwist({0, 0, 0, -j(3, 4), -j(4, 4), -j(5, 4)}), 3);
  expectNoFault(rig);
  expectWithinLimits(rig.measured, jogLimits());
  double worst = 0;
  for (const JointState& m : rig.measured) worst = std::max(worst, conditionNumber(m.positions));
  // Not exactly: checked at the setpoint and the rest, not between (80.01 was seen).
  EXPECT_LE(worst, kSingularStop + 1);
  EXPECT_GT(conditionNumber(rig.measured.back().positions), 0.9 * kSingularStop)
      << "it stopped far from the threshold";
  EXPECT_THAT(rig.lastReason(), HasSubstr("singularity"));
}

// Joint 6 at full speed towards its upper limit with the taper all but gone (from 11 mrad for a
// 10 mrad stop): it comes to rest JogJointStop short of the limit, not past it.
TEST(JogGuards, JointSixAtFullSpeedStopsJogJointStopBeforeItsLimit) {
  StartedJog s({"ArmDriver.JointControlActivity.JogJointSlowdown=0.011",
                "ArmDriver.JointControlActivity.JogJointStop=0.01"});
  JogSafetyRig& rig = s.rig;
  rig.hold(jointJog({0, 0, 0, 0, 0, 10}), 4);
  expectNoFault(rig);
  const double upper = jogLimits().upper[5];
  // The setpoints rest JogJointStop short of the limit: the jog's promise. The simulated arm,
  // tracking them, passes the last one by about 0.1 mrad as it settles (before and after the
  // joints ramped together): within the stop margin, which is there for that.
  double highest = -INFINITY, highestSent = -INFINITY;
  for (const JointState& m : rig.measured) highest = std::max(highest, m.positions[5]);
  for (const JointState& c : rig.setpoints) highestSent = std::max(highestSent, c.positions[5]);
  EXPECT_LE(highestSent, upper - 0.01 + 1e-9);
  EXPECT_LE(highest, upper - 0.01 + 5e-4);
  EXPECT_GT(rig.measured.back().positions[5], upper - 0.05) << "it stopped far from the limit";
  EXPECT_THAT(rig.lastReason(), HasSubstr("limit of joint 6"));
}

}  // namespace
