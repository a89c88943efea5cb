// The driver contract's stop and recover (docs/architecture.md): a stop brakes at once, drops
// trajectory and leaves the driver ready; with EndOnFault=false a fault holds until recover,
// which clears it only once the arm answers again. Checked on the simulated arm itself.
#include <array>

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
  void stopIssuedAt(double issued) { stopOut.write(StopCommand{"test", issued}); }
  double now() const { return star::toSeconds(clock.now()); }
  // A JOINT-like trajectory of joint 1 by 0.3 rad in 1 s from where the arm is, stamped.
  uint64_t publishIssuedAt(double issued) {
    JointTrajectory t = smoothMove(jointState().positions, 0, 0.3, 1.0);
    t.issued_at = issued;
    return publish(t);
  }
  // The states the driver reported for command `id`, in order.
  std::vector<ArmStatus> statusesOf(uint64_t id) const {
    std::vector<ArmStatus> out;
    for (const ArmStatus& st : statuses)
      if (st.command_id == id) out.push_back(st);
    return out;
  }
  // Command `id` never moved: no Moving or Done for it, and its one answer is the cancellation.
  void expectCancelled(uint64_t id, const ArmCallCounts& before) {
    const std::vector<ArmStatus> of = statusesOf(id);
    ASSERT_FALSE(of.empty()) << "no answer for command " << id;
    for (const ArmStatus& st : of) {
      EXPECT_NE(st.state, State::Moving) << "command " << id << " moved";
      EXPECT_NE(st.state, State::Done) << "command " << id << " ran";
    }
    EXPECT_EQ(of.back().state, State::Idle);
    EXPECT_THAT(of.back().reason, HasSubstr("cancelled by a stop"));
    EXPECT_EQ(counts().trajectories, before.trajectories) << "the arm was given the trajectory";
    EXPECT_EQ(counts().setpoints, before.setpoints) << "setpoints reached the arm";
  }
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

// Joint j's worst velocity, acceleration and jerk over a stream of setpoints one period apart,
// as ratios to the arm's limits (finite differences of the positions: what the arm is asked to
// do, whatever velocities came with them).
std::array<double, 3> worstRatios(const std::vector<JointState>& sent, const star::JointLimits& l,
                                  double dt) {
  std::array<double, 3> worst{0, 0, 0};
  for (size_t k = 3; k < sent.size(); ++k)
    for (size_t j = 0; j < l.maxVelocity.size(); ++j) {
      auto q = [&](size_t back) { return sent[k - back].positions[j]; };
      const double v = (q(0) - q(1)) / dt;
      const double a = (q(0) - 2 * q(1) + q(2)) / (dt * dt);
      const double jerk = (q(0) - 3 * q(1) + 3 * q(2) - q(3)) / (dt * dt * dt);
      worst[0] = std::max(worst[0], std::fabs(v) / l.maxVelocity[j]);
      worst[1] = std::max(worst[1], std::fabs(a) / l.maxAcceleration[j]);
      worst[2] = std::max(worst[2], std::fabs(jerk) / l.maxJerk[j]);
    }
  return worst;
}

// A stop while a LINEAR motion moves brakes along the line: the driver streams the brake (each
// setpoint checked as any other), the arm's own stop is not called, the tool stays on the line,
// no joint exceeds its velocity, acceleration or jerk limit, and the arm is at rest in about the
// time the joint braking hardest needs on its own. Then the driver is ready for the next motion.
TEST(StopCommand, MidMotionBrakesAlongThePathWithinTheLimitsAndTheDriverStaysReady) {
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
  const size_t sentBefore = rig.setpoints.size();
  rig.stop();
  rig.step(0.02);  // the driver's next period takes it
  ASSERT_TRUE(rig.last().has_value());
  EXPECT_EQ(rig.last()->state, State::Moving);
  EXPECT_EQ(rig.last()->reason, "stopping");
  std::optional<ArmStatus> stopped;
  double brakeTime = 0;
  for (int i = 0; i < 200 && !stopped; ++i) {
    rig.step(0.01);
    brakeTime += 0.01;
    if (rig.last() && rig.last()->command_id == id && rig.last()->state == State::Idle)
      stopped = rig.last();
  }
  ASSERT_TRUE(stopped.has_value()) << "not at rest 2 s after the stop";
  EXPECT_EQ(stopped->reason, "stopped");
  EXPECT_LT(rig.fastestJoint(), 1e-3);
  EXPECT_EQ(rig.counts().stops, before.stops) << "a controlled stop, not the arm's own";
  EXPECT_GT(rig.setpoints.size(), sentBefore + 5) << "the brake is streamed";
  const star::JointLimits limits = prob3Limits();
  const std::vector<JointState> brake(rig.setpoints.begin() + sentBefore - 3, rig.setpoints.end());
  const std::array<double, 3> worst = worstRatios(brake, limits, 0.01);
  EXPECT_LE(worst[0], 1.001) << "velocity";
  EXPECT_LE(worst[1], 1.001) << "acceleration";
  EXPECT_LE(worst[2], 1.01) << "jerk";
  EXPECT_LT(stopped->planned_max_path_deviation_m, 1e-4) << "the brake left the line";
  // No faster than the joint with the longest stop of its own (from its speed at the stop, within
  // its limits) allows, and not much slower (measured: 0.38 s against 0.36 s).
  const std::vector<double> v0 = rig.setpoints[sentBefore - 1].velocities;
  double alone = 0;
  for (size_t j = 0; j < v0.size(); ++j) {
    star::trajectory::JerkLimitedProfile p;
    ASSERT_TRUE(
        star::trajectory::JerkLimitedProfile::stopFrom(
            v0[j], 0.0, {limits.maxVelocity[j], limits.maxAcceleration[j], limits.maxJerk[j]}, p)
            .ok());
    alone = std::max(alone, p.duration());
  }
  EXPECT_GE(brakeTime, alone);
  EXPECT_LT(brakeTime, 1.25 * alone + 0.02) << "the joint braking hardest alone needs " << alone;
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
  rig.step(0.05);
  const ArmCallCounts before = rig.counts();
  rig.stop();
  rig.step(0.05);
  // With nothing moving, the arm's own stop holds it where it is (a controlled stop along a
  // path is only for a trajectory that moves).
  EXPECT_EQ(rig.counts().stops, before.stops + 1);
  ASSERT_TRUE(rig.last().has_value());
  EXPECT_EQ(rig.last()->state, State::Idle);
  EXPECT_EQ(rig.driver->state(), star::State::Running);
  auto done = rig.waitFor(rig.send(kGoal));
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->state, State::Done) << done->reason;
}

// A Stop wins against a motion command sent just before it, whichever reaches the driver first,
// and against a trajectory that reaches it in the stop's own cycle (the simulated clock makes
// "the same cycle" exact: both are written at one instant, between two periods).
TEST(StopCommand, InTheSameCycleAsAGoalCancelsItInEitherOrder) {
  for (const bool stopFirst : {false, true}) {
    SCOPED_TRACE(stopFirst ? "stop written before the goal" : "goal written before the stop");
    CommandRig rig;
    ASSERT_TRUE(rig.configure().ok());
    ASSERT_TRUE(rig.start().ok());
    const std::vector<double> q0 = rig.jointState().positions;
    const ArmCallCounts before = rig.counts();
    if (stopFirst) rig.stop();
    const uint64_t id = rig.send(kGoal);
    if (!stopFirst) rig.stop();
    rig.step(1.0);
    rig.expectCancelled(id, before);
    const std::vector<double> q = rig.jointState().positions;
    for (size_t j = 0; j < q.size(); ++j) EXPECT_NEAR(q[j], q0[j], 1e-9) << "joint " << j + 1;
    EXPECT_EQ(rig.driver->state(), star::State::Running);
    // Nothing is held against the next goal.
    auto next = rig.waitFor(rig.send(kOtherGoal));
    ASSERT_TRUE(next.has_value());
    EXPECT_EQ(next->state, State::Done) << next->reason;
  }
}

TEST(StopCommand, ATrajectoryArrivingInTheStopsCycleIsCancelledEvenIfIssuedAfterIt) {
  CommandRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  const ArmCallCounts before = rig.counts();
  const double t = rig.now();
  rig.stopIssuedAt(t);
  const uint64_t id = rig.publishIssuedAt(t + 0.001);  // later than the stop, same cycle
  rig.step(0.5);
  rig.expectCancelled(id, before);
}

// The fence is the stop's stamp plus one period (two requests that close may arrive in either
// order): a command issued up to it is cancelled when it arrives later (an Execute still being
// planned, or crossing a transport); one issued just after the fence runs.
TEST(StopCommand, CancelsWhatWasIssuedUpToOnePeriodAfterItAndNothingLater) {
  CommandRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  rig.step(1.0);  // stamps before the stop are then still positive (0 would be "unknown")
  const double stoppedAt = rig.now();
  rig.stopIssuedAt(stoppedAt);
  rig.step(0.02);  // the driver has taken the stop; the commands come in later cycles
  const double fence = stoppedAt + 0.01;  // JointControlActivity's period
  for (const double issued : {stoppedAt - 0.5, stoppedAt, stoppedAt + 0.005, fence}) {
    SCOPED_TRACE("issued " + std::to_string(issued - stoppedAt) + " s after the stop");
    const ArmCallCounts before = rig.counts();
    const uint64_t id = rig.publishIssuedAt(issued);
    rig.step(0.1);
    rig.expectCancelled(id, before);
  }
  const ArmCallCounts before = rig.counts();
  const uint64_t after = rig.publishIssuedAt(fence + 1e-6);  // just after the fence: accepted
  auto done = rig.waitForStatus(after);
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->state, State::Done) << done->reason;
  EXPECT_GT(rig.counts().setpoints, before.setpoints);
}

TEST(StopCommand, FromAClockAheadCancelsNothingIssuedAfterItReachedTheDriver) {
  CommandRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  rig.stopIssuedAt(rig.now() + 100);  // a sender whose clock is 100 s ahead
  rig.step(0.05);  // past the fence the driver sets: its own time of reading, plus a period
  const uint64_t id = rig.publishIssuedAt(rig.now());
  auto done = rig.waitForStatus(id);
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
