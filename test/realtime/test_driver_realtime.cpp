// Issue 15, goal 3, the driver's part: JointControlActivity streaming a trajectory to the
// simulated arm allocates nothing per period: read, joint_state, FK, the per-setpoint checks
// (limits, speed, tracking, the collision guard), the send, joint_command, and a progress report
// on arm_status and in the log every period (ProgressInterval at one period). Counted over the
// whole process; the test's own thread, which drives the simulated clock and drains what the
// driver published into vectors, is exempt.
#include <cmath>
#include "AllocationCounter.hpp"

#include "SafetyRig.hpp"
#include "star/manipulation_msgs/JogCommand.hpp"

namespace startest {
namespace {

using realtime::AllocationCounter;
using realtime::AllocationReport;
using realtime::Uncounted;

TEST(DriverRealtime, StreamingATrajectoryAllocatesNothingPerPeriod) {
  SafetyRig rig;
  // A report every period: the report path is in every measured cycle, not one in 25.
  const star::Status c = rig.configure({"ArmDriver.JointControlActivity.ProgressInterval=0.01"});
  ASSERT_TRUE(c.ok()) << c.message();
  ASSERT_TRUE(rig.start().ok());
  const std::vector<double> q0 = rig.jointState().positions;
  ASSERT_EQ(q0.size(), 6u);
  // Joint 1 turns by 1 rad in 40 s: 4000 periods of streaming, clear of the table and itself.
  const uint64_t id = rig.publish(smoothMove(q0, 0, 1.0, 40.0));
  Uncounted exempt;  // this thread
  // Warm-up: every buffer a period touches has had its largest message (the test's queue(1024)
  // of joint_command and queue(256) of arm_status have each slot written once).
  rig.step(12.0);
  ASSERT_TRUE(rig.statuses.empty() || rig.statuses.back().state == ArmStatus::State::Moving)
      << rig.statuses.back().reason;
  const size_t before = rig.counts().setpoints;
  AllocationCounter counter;
  counter.start();
  rig.step(22.0);  // 2200 periods
  const AllocationReport r = counter.stop();
  const size_t streamed = rig.counts().setpoints - before;
  EXPECT_GE(streamed, 2000u) << "the measured window must cover 2000 streaming periods";
  EXPECT_EQ(r.allocations, 0u) << r.describe() << " over " << streamed
                               << " periods (STAR_ABORT_ON_ALLOCATION=1 shows the first)";
  // And the motion was real: it goes on to its goal.
  auto done = rig.waitForStatus(id, 20);
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->state, ArmStatus::State::Done) << done->reason;
}

// Jogging (issue 28): the jog commands read, the jog controller's step (Jacobian, damped least
// squares, clearance queries), every setpoint guard, the send and the jog's reports, over 2000
// periods of jogs of joint 1 back and forth with a deadman stop between them.
TEST(DriverRealtime, JoggingAllocatesNothingPerPeriod) {
  SafetyRig rig;
  const star::Status c = rig.configure({"ArmDriver.JointControlActivity.ProgressInterval=0.01"});
  ASSERT_TRUE(c.ok()) << c.message();
  star::VPublisher<star::manipulation_msgs::JogCommand> jogOut{"test_jog"};
  jogOut.bind("jog_command", "inprocess");
  jogOut.setPath("realtime.jog");
  ASSERT_TRUE(rig.runtime.inProcess().connect(jogOut).ok());
  ASSERT_TRUE(rig.start().ok());
  star::manipulation_msgs::JogCommand there, back, up;
  there.velocities = {0.4, 0, 0, 0, 0, 0};
  back.velocities = {-0.4, 0, 0, 0, 0, 0};
  up.frame = star::manipulation_msgs::JogCommand::Frame::Base;
  up.twist = {0, 0.05, 0.02, 0, 0, 0};
  for (auto* j : {&there, &back, &up}) j->source = "a page with a name longer than a short string";
  Uncounted exempt;  // this thread
  // 1.5 s of each, then 0.5 s without commands (the deadman stops it), again and again.
  auto cycle = [&](double seconds) {
    for (double t = 0; t < seconds; t += 0.02) {
      const int phase = static_cast<int>(t / 2.0) % 3;
      if (std::fmod(t, 2.0) < 1.5) jogOut.write(phase == 0 ? there : phase == 1 ? back : up);
      rig.step(0.02);
    }
  };
  // Warm-up: every kind of period, every slot of the test's queue(1024) of joint_command written
  // once (jogs send a setpoint in three periods of four). A slot's string grows to the longest it
  // has held, once: every slot of every arm_status queue is written first with a reason longer
  // than any the jog says (which reasons come, and when, depends on where the jogs take the arm).
  star::VPublisher<ArmStatus> statusOut{"realtime_status"};
  statusOut.bind("arm_status", "inprocess");
  statusOut.setPath("realtime.status");
  ASSERT_TRUE(rig.runtime.inProcess().connect(statusOut).ok());
  ArmStatus longest;
  longest.reason.assign(255, 'x');
  for (int k = 0; k < 1024; ++k) {
    statusOut.write(longest);
    if (k % 64 == 63) rig.step(0.01);  // the test's own queue read out as it fills
  }
  rig.runtime.inProcess().disconnect(statusOut);
  cycle(36.0);
  const size_t before = rig.counts().setpoints;
  AllocationCounter counter;
  counter.start();
  cycle(24.0);
  const AllocationReport r = counter.stop();
  const size_t streamed = rig.counts().setpoints - before;
  EXPECT_GE(streamed, 1500u);
  EXPECT_EQ(r.allocations, 0u) << r.describe() << " over " << streamed << " jog setpoints";
  EXPECT_EQ(rig.driver->state(), star::State::Running);
  rig.runtime.inProcess().disconnect(jogOut);
}

}  // namespace
}  // namespace startest
