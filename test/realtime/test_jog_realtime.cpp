// The JogController's step() allocates nothing after configure and start: every allocation of
// the process is counted over 2000 periods of jogs of every kind (twists in both frames into the
// table and away, a joint jog, the deadman stop), on the real kinematics and collision plugins.
#include <gtest/gtest.h>

#include "AllocationCounter.hpp"
#include "CollisionFixture.hpp"
#include "KinematicsFixture.hpp"
#include "star/jogging/JogController.hpp"

namespace {

using star::manipulation_msgs::JogCommand;

TEST(JogRealtime, StepAllocatesNothing) {
  auto kin = startest::loadKinematics(startest::kKdlPlugin);
  ASSERT_TRUE(kin.status.ok()) << kin.status.message();
  auto col = startest::loadCollision();
  ASSERT_TRUE(col.status.ok()) << col.status.message();
  star::jogging::JogController jog;
  ASSERT_TRUE(jog.configure({}, kin.k->limits(), *kin.k, col.c.get()).ok());
  ASSERT_TRUE(jog.start({0, 0.3, 1.2, 0, 1.6415927, 0}).ok());
  JogCommand down, up, joint;
  down.frame = JogCommand::Frame::Base;
  down.twist = {0, 0, -1, 0, 0, 0.3};
  up.frame = JogCommand::Frame::Tool;
  up.twist = {0.05, 0, -1, 0.2, 0, 0};
  joint.velocities = {0.5, -0.2, 0, 0, 0.4, 1};
  std::string reason;
  reason.reserve(256);
  int stopped = 0, slowed = 0;
  auto cycle = [&](int k) {
    const int phase = k % 400;
    const JogCommand* c = phase < 150 ? &down : phase < 250 ? &up : phase < 320 ? &joint : nullptr;
    const star::jogging::JogStep s = jog.step(c, c ? 0.0 : 1.0);
    jog.describe(s, reason);
    stopped += s.state == star::jogging::JogState::Stopped ? 1 : 0;
    slowed += s.state == star::jogging::JogState::Slowed ? 1 : 0;
  };
  for (int k = 0; k < 400; ++k) cycle(k);  // warm-up: every path once
  startest::realtime::AllocationCounter counter;
  counter.start();
  for (int k = 0; k < 2000; ++k) cycle(k);
  const startest::realtime::AllocationReport r = counter.stop();
  EXPECT_EQ(r.allocations, 0u) << r.describe();
  // Every kind of step was taken while counting.
  EXPECT_GT(stopped, 0);
  EXPECT_GT(slowed, 0);
}

}  // namespace
