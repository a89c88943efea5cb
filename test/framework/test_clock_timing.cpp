// Periodic timing on the simulated clock: exact task counts, overruns, both overrun policies.
#include <vector>

#include "TestSupport.hpp"

namespace {

using namespace std::chrono_literals;
using star::Cycle;
using star::Status;

class CountingActivity final : public star::PeriodicActivity {
 public:
  explicit CountingActivity(star::StarComponent& c) : PeriodicActivity(c, "Counting", 0.01) {}
  std::vector<star::Time> taskTimes;
  std::vector<star::Duration> missedLate;
  int spendAtTask = -1;  // task index at which the task "takes" spendFor of simulated time
  star::Duration spendFor{0};
  star::SimulatedClock* sim = nullptr;

 protected:
  Status updateHook(const Cycle& /*cycle*/) override {
    taskTimes.push_back(clock().now());
    if (static_cast<int>(taskTimes.size()) - 1 == spendAtTask) sim->spend(spendFor);
    return Status::Ok();
  }
  void overrunHook(star::Duration late) override { missedLate.push_back(late); }
};

class CountingComponent final : public star::StarComponent {
 public:
  CountingActivity activity{*this};
};

struct Rig {
  star::SimulatedClock clock;
  star::SimulatedClock::Participant holder{clock};  // time holds still until the test sleeps
  star::Runtime runtime{clock, startest::testLoader()};
  CountingComponent component;
  ~Rig() {
    component.stop();
    component.cleanup();
  }

  void configure(const std::string& props) {
    component.setName("C");
    auto cfg = startest::cfgFromText(
        "<component name=\"C\"><activity name=\"Counting\">"
        "<properties>" +
        props + "</properties></activity></component>");
    ASSERT_TRUE(component.configure(cfg, {}, runtime).ok());
    component.activity.sim = &clock;
  }
};

TEST(PeriodicTiming, ExactTaskCountOnSimulatedClock) {
  Rig rig;
  rig.configure("<property name=\"Period\">0.01</property>");
  ASSERT_TRUE(rig.component.start().ok());
  rig.holder.sleepUntil(star::Time(1005ms));         // between the deadlines 1.000 and 1.010
  EXPECT_EQ(rig.component.activity.cycles(), 101u);  // t = 0, 0.01, ..., 1.00
  EXPECT_EQ(rig.component.activity.overruns(), 0u);
  ASSERT_TRUE(rig.component.stop().ok());
  const auto& t = rig.component.activity.taskTimes;
  ASSERT_EQ(t.size(), 101u);
  for (size_t i = 0; i < t.size(); ++i) EXPECT_EQ(t[i], star::Time(10ms * i)) << i;
}

TEST(PeriodicTiming, OverrunCallsMissedAndSkipsToNextDeadline) {
  Rig rig;
  rig.configure(
      "<property name=\"Period\">0.01</property>"
      "<property name=\"OverrunPolicy\">skip</property>");
  rig.component.activity.spendAtTask = 3;  // task at t=30ms runs until t=55ms
  rig.component.activity.spendFor = 25ms;
  ASSERT_TRUE(rig.component.start().ok());
  rig.holder.sleepUntil(star::Time(105ms));
  ASSERT_TRUE(rig.component.stop().ok());
  const auto& a = rig.component.activity;
  EXPECT_EQ(a.overruns(), 1u);
  ASSERT_EQ(a.missedLate.size(), 1u);
  EXPECT_EQ(a.missedLate[0], star::Duration(15ms));  // next deadline was 40ms, ended at 55ms
  // Deadlines 40 and 50 are skipped: 0,10,20,30, then 60,70,80,90,100.
  std::vector<star::Time> expected;
  for (int ms : {0, 10, 20, 30, 60, 70, 80, 90, 100}) expected.push_back(star::Time(1ms * ms));
  EXPECT_EQ(a.taskTimes, expected);
}

TEST(PeriodicTiming, OverrunWithCatchUpRunsMissedCyclesBackToBack) {
  Rig rig;
  rig.configure(
      "<property name=\"Period\">0.01</property>"
      "<property name=\"OverrunPolicy\">catchup</property>");
  rig.component.activity.spendAtTask = 3;
  rig.component.activity.spendFor = 25ms;
  ASSERT_TRUE(rig.component.start().ok());
  rig.holder.sleepUntil(star::Time(105ms));
  ASSERT_TRUE(rig.component.stop().ok());
  const auto& a = rig.component.activity;
  // The cycles due at 40 and 50 both run at 55ms. Overruns: the task at 30 (ended at 55, after
  // the deadline 40) and the one for 40 (ended at 55, after the deadline 50).
  EXPECT_EQ(a.overruns(), 2u);
  std::vector<star::Time> expected;
  for (int ms : {0, 10, 20, 30, 55, 55, 60, 70, 80, 90, 100})
    expected.push_back(star::Time(1ms * ms));
  EXPECT_EQ(a.taskTimes, expected);
  EXPECT_EQ(a.cycles(), 11u);
}

// What the real-time clock promises whatever the load: a task never starts before its
// deadline (start + k periods, absolute, so no drift), and the tasks start in order. How late
// they are is measured in the benchmarks, not bounded here.
TEST(PeriodicTiming, RealtimeClockNeverStartsATaskBeforeItsDeadline) {
  star::RealtimeClock clock;
  star::Runtime runtime(clock, startest::testLoader());
  CountingComponent c;
  c.setName("C");
  auto cfg = startest::cfgFromText(
      "<component name=\"C\"><activity name=\"Counting\"><properties>"
      "<property name=\"Period\">0.005</property></properties></activity></component>");
  ASSERT_TRUE(c.configure(cfg, {}, runtime).ok());
  const star::Time before = clock.now();
  ASSERT_TRUE(c.start().ok());
  // Wait for the cycles themselves; the bound only keeps a broken activity from hanging.
  const auto giveUp = std::chrono::steady_clock::now() + 30s;
  while (c.activity.cycles() < 20 && std::chrono::steady_clock::now() < giveUp)
    std::this_thread::sleep_for(1ms);
  ASSERT_TRUE(c.stop().ok());
  const auto& times = c.activity.taskTimes;
  ASSERT_GE(times.size(), 20u);
  for (size_t i = 0; i < times.size(); ++i) {
    EXPECT_GE(times[i], before + star::Duration(5ms) * int64_t(i)) << "task " << i << " early";
    if (i > 0) {
      EXPECT_GT(times[i], times[i - 1]);
    }
  }
}

TEST(SimulatedClock, IdleParticipantsLetTimeJumpToEarliestDeadline) {
  star::SimulatedClock clock(star::Time(5s));
  star::SimulatedClock::Participant p(clock);
  EXPECT_EQ(clock.now(), star::Time(5s));
  p.sleepFor(250ms);
  EXPECT_EQ(clock.now(), star::Time(5250ms));
}

}  // namespace
