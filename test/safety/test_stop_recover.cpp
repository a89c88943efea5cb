// The driver contract's stop and recover (ARCHITECTURE.md): a stop brakes at once, drops the
// trajectory and leaves the driver ready; with EndOnFault=false a fault holds until recover,
// which clears it only once the arm answers again. Checked on the simulated arm itself.
#include "SafetyRig.hpp"
#include "star/manipulation_msgs/DriverCommands.hpp"

namespace startest {
namespace {

using star::Transform3D;
using star::manipulation_msgs::RecoverCommand;
using star::manipulation_msgs::StopCommand;
using ::testing::HasSubstr;
using State = ArmStatus::State;

struct CommandRig : SafetyRig {
  star::VPublisher<StopCommand> stopOut{"test_stop"};
  star::VPublisher<RecoverCommand> recoverOut{"test_recover"};

  star::Status configure(const std::vector<std::string>& sets = {}) {
    if (star::Status s = SafetyRig::configure(sets); !s) return s;
    stopOut.bind("stop", "inprocess");
    recoverOut.bind("recover", "inprocess");
    for (star::PortBase* p : std::initializer_list<star::PortBase*>{&stopOut, &recoverOut}) {
      p->setPath("commands." + p->name());
      if (star::Status s = runtime.inProcess().connect(*p); !s) return s;
    }
    return star::Status::Ok();
  }
  ~CommandRig() {
    if (!driver) return;
    driver->stop();
    for (star::PortBase* p : std::initializer_list<star::PortBase*>{&stopOut, &recoverOut})
      runtime.inProcess().disconnect(*p);
  }
  void stop() { stopOut.write(StopCommand{"test"}); }
  void recover() { recoverOut.write(RecoverCommand{"test"}); }
  // The last status the driver published, after the command with id `id` if given.
  std::optional<ArmStatus> last() const {
    if (statuses.empty()) return std::nullopt;
    return statuses.back();
  }
  double fastestJoint() {
    double v = 0;
    for (double x : jointState().velocities) v = std::max(v, std::fabs(x));
    return v;
  }
};

const Transform3D kGoal = Transform3D::fromXYZRPY(0.30, 0.20, 0.25, M_PI, 0, M_PI);
const Transform3D kOtherGoal = Transform3D::fromXYZRPY(0.25, -0.20, 0.30, M_PI, 0, M_PI);

TEST(StopCommand, MidMotionBrakesWithinTheLimitsAndTheDriverStaysReadyForTheNextMotion) {
  CommandRig rig;
  {
    const star::Status c = rig.configure();
    ASSERT_TRUE(c.ok()) << c.message();
  }
  ASSERT_TRUE(rig.start().ok());
  const uint64_t id = rig.send(kGoal);
  rig.step(0.8);
  ASSERT_GT(rig.fastestJoint(), 0.05) << "the arm should be moving before the stop";
  const ArmCallCounts before = rig.counts();
  rig.stop();
  rig.step(0.02);  // the driver's next period takes it
  const std::optional<ArmStatus> s = rig.last();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->state, State::Idle);
  EXPECT_EQ(s->reason, "stopped");
  const ArmCallCounts at = rig.counts();
  EXPECT_EQ(at.stops, before.stops + 1) << "the arm itself was told to stop";
  EXPECT_EQ(at.setpointsSinceStop, 0u) << "no setpoint after the stop";
  // Braking at once and within the limits: no joint gets faster than it was at the stop (no
  // overshoot that comes back), and the arm is at rest within a second.
  const double atStop = rig.fastestJoint();
  for (int i = 0; i < 20; ++i) {
    rig.step(0.05);
    EXPECT_LE(rig.fastestJoint(), atStop + 1e-6) << 0.05 * (i + 1) << " s after the stop";
  }
  EXPECT_LT(rig.fastestJoint(), 1e-3);
  EXPECT_EQ(rig.counts().setpoints, at.setpoints);
  for (const ArmStatus& st : rig.statuses)
    EXPECT_FALSE(st.command_id == id && st.state == State::Done);
  EXPECT_EQ(rig.driver->state(), star::State::Running) << "stop is not an error";
  // And connected: the next motion runs to its goal.
  auto next = rig.waitFor(rig.send(kOtherGoal));
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(next->state, State::Done) << next->reason;
}

TEST(StopCommand, WhileIdleIsHarmless) {
  CommandRig rig;
  {
    const star::Status c = rig.configure();
    ASSERT_TRUE(c.ok()) << c.message();
  }
  ASSERT_TRUE(rig.start().ok());
  rig.stop();
  rig.step(0.05);
  ASSERT_TRUE(rig.last().has_value());
  EXPECT_EQ(rig.last()->state, State::Idle);
  EXPECT_EQ(rig.driver->state(), star::State::Running);
  auto done = rig.waitFor(rig.send(kGoal));
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->state, State::Done) << done->reason;
}

TEST(RecoverCommand, AFaultHoldsNothingIsSentUntilRecoverAndRecoverClearsItOnceTheArmAnswers) {
  CommandRig rig;
  ASSERT_TRUE(rig.configure({"ArmDriver.JointControlActivity.EndOnFault=false",
                             "ArmDriver.ArmInterface.RefuseSetpointsAfter=40"})
                  .ok());
  ASSERT_TRUE(rig.start().ok());
  auto r = rig.waitFor(rig.send(kGoal));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->state, State::Error);
  EXPECT_THAT(r->reason, HasSubstr("refused the setpoint"));
  EXPECT_EQ(rig.driver->state(), star::State::Running) << "the driver holds, it does not end";
  const ArmCallCounts held = rig.counts();
  EXPECT_EQ(held.setpointsSinceStop, 0u);
  // Held: a new trajectory is refused, naming the fault, and nothing reaches the arm.
  rig.statuses.clear();
  const uint64_t refused = rig.send(kOtherGoal);
  auto no = rig.waitFor(refused, 2);
  ASSERT_TRUE(no.has_value());
  EXPECT_EQ(no->state, State::Error);
  EXPECT_THAT(no->reason, HasSubstr("send recover first"));
  EXPECT_THAT(no->reason, HasSubstr("refused the setpoint"));
  EXPECT_EQ(rig.counts().setpoints, held.setpoints);
  // Recover: the arm answers, so the driver is ready again.
  rig.statuses.clear();
  rig.recover();
  rig.step(0.05);
  ASSERT_TRUE(rig.last().has_value());
  EXPECT_EQ(rig.last()->state, State::Idle);
  EXPECT_EQ(rig.last()->reason, "recovered");
  // The arm still refuses (its fault injection stays): the next motion faults again at once,
  // checked as the first one was.
  auto again = rig.waitFor(rig.send(kOtherGoal));
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->state, State::Error);
  EXPECT_THAT(again->reason, HasSubstr("refused the setpoint"));
  EXPECT_EQ(rig.counts().setpointsSinceStop, 0u);
}

TEST(RecoverCommand, IsRefusedWhileTheCauseRemains) {
  CommandRig rig;
  ASSERT_TRUE(rig.configure({"ArmDriver.JointControlActivity.EndOnFault=false",
                             "ArmDriver.ArmInterface.StopAnsweringAfter=60"})
                  .ok());
  ASSERT_TRUE(rig.start().ok());
  auto r = rig.waitFor(rig.send(kGoal));
  ASSERT_TRUE(r.has_value());
  EXPECT_THAT(r->reason, HasSubstr("stopped answering"));
  const ArmCallCounts held = rig.counts();
  rig.statuses.clear();
  rig.recover();
  rig.step(0.05);
  ASSERT_TRUE(rig.last().has_value());
  EXPECT_EQ(rig.last()->state, State::Error);
  EXPECT_THAT(rig.last()->reason, HasSubstr("recover failed"));
  EXPECT_THAT(rig.last()->reason, HasSubstr("stopped answering"));
  rig.step(0.5);
  EXPECT_EQ(rig.counts().setpoints, held.setpoints);
  EXPECT_EQ(rig.driver->state(), star::State::Running);
}

TEST(RecoverCommand, WithoutAFaultChangesNothing) {
  CommandRig rig;
  {
    const star::Status c = rig.configure();
    ASSERT_TRUE(c.ok()) << c.message();
  }
  ASSERT_TRUE(rig.start().ok());
  rig.recover();
  rig.step(0.05);
  ASSERT_TRUE(rig.last().has_value());
  EXPECT_EQ(rig.last()->state, State::Idle);
  EXPECT_THAT(rig.last()->reason, HasSubstr("no fault"));
}

}  // namespace
}  // namespace startest
