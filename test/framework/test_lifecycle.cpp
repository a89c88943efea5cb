// Lifecycle: transitions, failing and throwing hooks, recover, bounded stop.
#include <atomic>
#include <thread>

#include "TestSupport.hpp"

namespace {

using namespace std::chrono_literals;
using star::State;
using star::Cycle;
using star::Status;
using ::testing::HasSubstr;

class HookActivity final : public star::PeriodicActivity {
 public:
  HookActivity(star::StarComponent& c, std::string name) : PeriodicActivity(c, name, 0.001) {}
  std::atomic<int> tasks{0}, setups{0}, quits{0};
  std::atomic<int> failTaskAt{-1};
  std::atomic<bool> throwInTask{false}, failSetup{false}, failInit{false};
  std::atomic<bool> hangInTask{false}, releaseHang{false};

 protected:
  Status configureHook() override {
    return failInit ? Status::Failure("init refused on purpose") : Status::Ok();
  }
  Status startHook() override {
    ++setups;
    return failSetup ? Status::Failure("setup refused on purpose") : Status::Ok();
  }
  Status updateHook(const Cycle& /*cycle*/) override {
    const int n = ++tasks;
    if (throwInTask) throw std::runtime_error("boom from task");
    if (n == failTaskAt) return Status::Failure("task failed on purpose");
    while (hangInTask && !releaseHang) std::this_thread::sleep_for(1ms);
    return Status::Ok();
  }
  Status stopHook() override {
    ++quits;
    return Status::Ok();
  }
};

class TwoActivities final : public star::StarComponent {
 public:
  TwoActivities() { setName("Two"); }
  HookActivity a{*this, "A"};
  HookActivity b{*this, "B"};
};

struct Rig {
  star::RealtimeClock clock;
  star::Runtime runtime{clock, startest::testLoader()};
  TwoActivities c;
  ~Rig() {  // also when an assertion returned early: no thread outlives its activity
    c.a.releaseHang = true;
    startest::tearDown(c);
  }
  Status configure() {
    return c.configure(startest::cfgFromText("<component name=\"Two\"/>"), {}, runtime);
  }
  template <class Pred>
  bool waitFor(Pred p, std::chrono::milliseconds bound = 2000ms) {
    const auto until = std::chrono::steady_clock::now() + bound;
    while (!p()) {
      if (std::chrono::steady_clock::now() > until) return false;
      std::this_thread::sleep_for(1ms);
    }
    return true;
  }
};

TEST(Lifecycle, NormalTransitions) {
  Rig r;
  EXPECT_EQ(r.c.state(), State::Created);
  EXPECT_FALSE(r.c.start().ok());  // cannot start before configure
  ASSERT_TRUE(r.configure().ok());
  EXPECT_EQ(r.c.state(), State::Configured);
  EXPECT_EQ(r.c.a.state(), State::Configured);
  ASSERT_TRUE(r.c.start().ok());
  EXPECT_EQ(r.c.state(), State::Running);
  ASSERT_TRUE(r.waitFor([&] { return r.c.a.tasks > 3 && r.c.b.tasks > 3; }));
  ASSERT_TRUE(r.c.stop().ok());
  EXPECT_EQ(r.c.state(), State::Stopped);
  EXPECT_EQ(r.c.a.state(), State::Stopped);
  EXPECT_EQ(r.c.a.setups, 1);
  EXPECT_EQ(r.c.a.quits, 1);
  // Restart from Stopped.
  ASSERT_TRUE(r.c.start().ok());
  ASSERT_TRUE(r.waitFor([&] { return r.c.a.setups == 2; }));
  ASSERT_TRUE(r.c.stop().ok());
  EXPECT_EQ(r.c.a.quits, 2);
  r.c.cleanup();
  EXPECT_EQ(r.c.state(), State::Created);
}

// The guards, as RTT's TaskCore keeps them: cleanup only from a stopped component, each
// refusal naming the state and what to do, and nothing changed by it.
TEST(Lifecycle, CleanupOnlyFromAStoppedState) {
  Rig r;
  ASSERT_TRUE(r.configure().ok());
  Status again = r.configure();
  ASSERT_FALSE(again.ok());
  EXPECT_THAT(again.message(), HasSubstr("Two: cannot configure from state Configured"));
  ASSERT_TRUE(r.c.start().ok());
  Status s = r.c.cleanup();
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("Two: cannot clean up from state Running"));
  EXPECT_THAT(s.message(), HasSubstr("stop it first"));
  EXPECT_EQ(r.c.state(), State::Running);
  const int before = r.c.a.tasks;
  ASSERT_TRUE(r.waitFor([&] { return r.c.a.tasks > before + 2; }));  // still running
  ASSERT_TRUE(r.c.stop().ok());
  ASSERT_TRUE(r.c.cleanup().ok());
  EXPECT_EQ(r.c.state(), State::Created);
  EXPECT_TRUE(r.c.cleanup().ok());  // nothing left to undo

  r.c.a.failTaskAt = r.c.a.tasks + 2;
  ASSERT_TRUE(r.configure().ok());
  ASSERT_TRUE(r.c.start().ok());
  ASSERT_TRUE(r.waitFor([&] { return r.c.state() == State::Error; }));
  ASSERT_TRUE(r.c.stop().ok());
  s = r.c.cleanup();
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("cannot clean up from state Error"));
  EXPECT_THAT(s.message(), HasSubstr("recover it first"));
  EXPECT_EQ(r.c.state(), State::Error);
  r.c.a.failTaskAt = -1;
  ASSERT_TRUE(r.c.recover().ok());
  ASSERT_TRUE(r.c.cleanup().ok());
  EXPECT_EQ(r.c.state(), State::Created);
}

TEST(Lifecycle, FailingInitLeavesComponentCreated) {
  Rig r;
  r.c.b.failInit = true;
  Status s = r.configure();
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("Two.B"));
  EXPECT_THAT(s.message(), HasSubstr("init refused on purpose"));
  EXPECT_EQ(r.c.state(), State::Created);
}

TEST(Lifecycle, FailingTaskPutsComponentInErrorAndStopsTheOthers) {
  Rig r;
  r.c.a.failTaskAt = 5;
  ASSERT_TRUE(r.configure().ok());
  ASSERT_TRUE(r.c.start().ok());
  ASSERT_TRUE(r.waitFor([&] { return r.c.state() == State::Error; }));
  // The other activity was asked to stop and ran its stopHook().
  ASSERT_TRUE(r.waitFor([&] { return r.c.b.quits == 1; }));
  EXPECT_EQ(r.c.a.state(), State::Error);
  EXPECT_THAT(r.c.a.error().message(), HasSubstr("task failed on purpose"));
  EXPECT_THAT(r.c.error().message(), HasSubstr("Two.A"));
  EXPECT_EQ(r.c.a.tasks, 5);
  ASSERT_TRUE(r.c.stop().ok());
  EXPECT_EQ(r.c.state(), State::Error);  // stop does not hide an error
  auto outcome = r.runtime.outcome();    // reported before the failed thread ended
  ASSERT_TRUE(outcome.has_value());
  EXPECT_EQ(outcome->kind, star::DeploymentOutcome::Kind::Failed);
  EXPECT_EQ(outcome->who, "Two.A");

  // recover() returns to Configured, and the component runs again.
  r.c.a.failTaskAt = -1;
  ASSERT_TRUE(r.c.recover().ok());
  EXPECT_EQ(r.c.state(), State::Configured);
  EXPECT_EQ(r.c.a.state(), State::Configured);
  EXPECT_TRUE(r.c.a.error().ok());
  ASSERT_TRUE(r.c.start().ok());
  const int before = r.c.a.tasks;
  ASSERT_TRUE(r.waitFor([&] { return r.c.a.tasks > before + 3; }));
  ASSERT_TRUE(r.c.stop().ok());
  EXPECT_EQ(r.c.state(), State::Stopped);
  r.c.cleanup();
}

TEST(Lifecycle, ThrowingHookIsAnErrorWithTheMessage) {
  Rig r;
  r.c.b.throwInTask = true;
  ASSERT_TRUE(r.configure().ok());
  ASSERT_TRUE(r.c.start().ok());
  ASSERT_TRUE(r.waitFor([&] { return r.c.b.state() == State::Error; }));
  EXPECT_THAT(r.c.b.error().message(), HasSubstr("boom from task"));
  ASSERT_TRUE(r.c.stop().ok());
  EXPECT_EQ(r.c.a.quits, 1);
  r.c.cleanup();
}

TEST(Lifecycle, FailingSetupIsAnError) {
  Rig r;
  r.c.a.failSetup = true;
  ASSERT_TRUE(r.configure().ok());
  ASSERT_TRUE(r.c.start().ok());
  ASSERT_TRUE(r.waitFor([&] { return r.c.state() == State::Error; }));
  EXPECT_THAT(r.c.a.error().message(), HasSubstr("startHook failed: setup refused on purpose"));
  ASSERT_TRUE(r.c.stop().ok());
  EXPECT_EQ(r.c.a.tasks, 0);
  r.c.cleanup();
}

TEST(Lifecycle, StopOfAHangingTaskIsBoundedAndReported) {
  Rig r;
  r.c.a.hangInTask = true;
  ASSERT_TRUE(r.configure().ok());
  ASSERT_TRUE(r.c.start().ok());
  ASSERT_TRUE(r.waitFor([&] { return r.c.a.tasks >= 1; }));
  const auto t0 = std::chrono::steady_clock::now();
  Status s = r.c.stop(100ms);
  const auto took = std::chrono::steady_clock::now() - t0;
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("Two.A"));
  EXPECT_THAT(s.message(), HasSubstr("did not finish within 100 ms"));
  EXPECT_LT(took, 1500ms);
  // Let the hook finish, so that the thread can be joined and nothing leaks.
  r.c.a.releaseHang = true;
  ASSERT_TRUE(r.c.stop(2000ms).ok());
  r.c.cleanup();
}

class SlowSporadic final : public star::SporadicActivity {
 public:
  explicit SlowSporadic(star::StarComponent& c) : SporadicActivity(c, "Slow") {
    registerSubscriber(in, [](star::VariantActivity* va) {
      auto* self = static_cast<SlowSporadic*>(va);
      int v = 0;
      self->in.read(v);
      ++self->started;
      std::this_thread::sleep_for(20ms);
      ++self->finished;
    });
  }
  star::VSubscriber<int> in{"in", star::Semantics::queue(100)};
  std::atomic<int> started{0}, finished{0};
};

TEST(Lifecycle, StopWhileCallbacksRunWaitsForTheCurrentOneOnly) {
  class C final : public star::StarComponent {
   public:
    SlowSporadic s{*this};
  } c;
  c.setName("C");
  star::RealtimeClock clock;
  star::Runtime runtime(clock, startest::testLoader());
  star::VPublisher<int> pub("pub");
  pub.setPath("test.pub");
  pub.bind("in", "inprocess");
  ASSERT_TRUE(c.configure(startest::cfgFromText("<component name=\"C\"/>"), {}, runtime).ok());
  ASSERT_TRUE(runtime.inProcess().connect(pub).ok());
  ASSERT_TRUE(c.start().ok());
  for (int i = 0; i < 50; ++i) pub.write(i);
  for (int i = 0; i < 5000 && c.s.started == 0; ++i) std::this_thread::sleep_for(1ms);
  ASSERT_GT(c.s.started, 0);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(c.stop(1000ms).ok());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 500ms);
  EXPECT_EQ(c.s.started, c.s.finished);  // the running callback completed
  EXPECT_LT(c.s.finished, 50);           // queued ones were not all drained
  runtime.inProcess().disconnect(pub);
  c.cleanup();
}

}  // namespace
