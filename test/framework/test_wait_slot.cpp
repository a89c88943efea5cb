// The realtime clock's futex wait slot: deadlines, no wake-up lost between two threads or from
// several producers, a wake before the first wait, the wake counter wrapping, signals during a
// wait, far deadlines (the wait must sleep, not spin), and activities stopped while their slot
// is woken hard.
#include <pthread.h>
#include <signal.h>
#include <time.h>

#include <atomic>
#include <thread>
#include <vector>

#include "TestSupport.hpp"
#include "WaitUntil.hpp"

namespace {

using namespace std::chrono_literals;
using star::Cycle;
using star::Status;

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + double(ts.tv_nsec) / 1e9;
}

TEST(WaitSlot, AWaitNothingWakesEndsAtItsDeadline) {
  star::RealtimeClock clock;
  star::WaitSlot slot;
  const std::function<bool()> never = [] { return false; };
  const star::Time deadline = clock.now() + star::Duration(20ms);
  EXPECT_FALSE(clock.waitUntil(slot, deadline, never));
  EXPECT_GE(clock.now(), deadline);
  // A deadline already past: one look at ready(), no sleep.
  EXPECT_FALSE(clock.waitUntil(slot, clock.now() - star::Duration(1s), never));
  const std::function<bool()> always = [] { return true; };
  EXPECT_TRUE(clock.waitUntil(slot, clock.now() - star::Duration(1s), always));
  EXPECT_EQ(slot.sleepers.load(), 0u);
}

// Two threads hand a token back and forth `rounds` times, each waking the other: a wake-up lost
// in the window between a waiter's last look at ready() and its sleep would leave that waiter
// asleep until its 10 s deadline. Returns the rounds completed.
int handOffs(star::RealtimeClock& clock, star::WaitSlot& pingSlot, star::WaitSlot& pongSlot,
             int rounds) {
  std::atomic<int> ping{0}, pong{0};
  std::thread ponger([&] {
    for (int i = 1; i <= rounds; ++i) {
      const std::function<bool()> pinged = [&] { return ping.load() >= i; };
      if (!clock.waitUntil(pingSlot, clock.now() + star::Duration(10s), pinged)) return;
      pong.store(i);
      clock.wake(pongSlot);
    }
  });
  for (int i = 1; i <= rounds; ++i) {
    ping.store(i);
    clock.wake(pingSlot);
    const std::function<bool()> ponged = [&] { return pong.load() >= i; };
    if (!clock.waitUntil(pongSlot, clock.now() + star::Duration(10s), ponged)) break;
  }
  ponger.join();
  return pong.load();
}

TEST(WaitSlot, NoWakeUpIsLostInManyHandOffs) {
  star::RealtimeClock clock;
  star::WaitSlot pingSlot, pongSlot;
  EXPECT_EQ(handOffs(clock, pingSlot, pongSlot, 20000), 20000);
}

TEST(WaitSlot, AWakeBeforeTheFirstWaitIsNotLost) {
  star::RealtimeClock clock;
  star::WaitSlot slot;
  std::atomic<bool> go{false};
  go.store(true);
  clock.wake(slot);
  const std::function<bool()> ready = [&] { return go.load(); };
  const auto before = clock.now();
  EXPECT_TRUE(clock.waitUntil(slot, clock.now() + star::Duration(5s), ready));
  EXPECT_LT(clock.now() - before, star::Duration(2s)) << "slept towards its deadline";
}

// Several producers, each bumping a counter and waking; the waiter sleeps between counts. A lost
// wake-up leaves it asleep until its 5 s deadline.
TEST(WaitSlot, ManyProducersLoseNoWakeUp) {
  star::RealtimeClock clock;
  star::WaitSlot slot;
  constexpr int kProducers = 3, kEach = 5000;
  std::atomic<int> count{0};
  std::vector<std::thread> producers;
  for (int p = 0; p < kProducers; ++p)
    producers.emplace_back([&, p] {
      for (int i = 0; i < kEach; ++i) {
        count.fetch_add(1);
        clock.wake(slot);
        if ((i + p) % 7 == 0) std::this_thread::yield();
      }
    });
  int seen = 0, timeouts = 0;
  while (seen < kProducers * kEach) {
    const std::function<bool()> more = [&] { return count.load() > seen; };
    if (!clock.waitUntil(slot, clock.now() + star::Duration(5s), more)) {
      ++timeouts;
      break;
    }
    seen = count.load();
  }
  for (auto& t : producers) t.join();
  EXPECT_EQ(timeouts, 0);
  EXPECT_EQ(seen, kProducers * kEach);
  EXPECT_EQ(slot.sleepers.load(), 0u);
}

// The counter is compared for equality only: hand-offs across 2^32 lose nothing.
TEST(WaitSlot, TheWakeCounterWrapsWithoutLoss) {
  star::RealtimeClock clock;
  star::WaitSlot pingSlot, pongSlot;
  pingSlot.wakes.store(0xFFFFFFFFu - 500u);
  pongSlot.wakes.store(0xFFFFFFFFu - 700u);
  EXPECT_EQ(handOffs(clock, pingSlot, pongSlot, 2000), 2000);
  EXPECT_LT(pingSlot.wakes.load(), 0x10000u) << "the counter did not wrap";
}

void onSignal(int) {}

// Signals (a handler without SA_RESTART: the futex returns EINTR) neither end a wait before its
// deadline nor make it miss the wake that follows.
TEST(WaitSlot, SignalsDuringAWaitNeitherEndItEarlyNorLoseTheWake) {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  struct sigaction old {};
  ASSERT_EQ(sigaction(SIGUSR1, &sa, &old), 0);
  star::RealtimeClock clock;
  star::WaitSlot slot;
  const pthread_t waiter = pthread_self();
  std::atomic<bool> stopSignals{false}, go{false};
  std::atomic<int> sent{0};
  std::thread signaller([&] {
    while (!stopSignals.load()) {
      pthread_kill(waiter, SIGUSR1);
      sent.fetch_add(1);
      std::this_thread::sleep_for(500us);
    }
  });
  const std::function<bool()> never = [] { return false; };
  const star::Time deadline = clock.now() + star::Duration(100ms);
  EXPECT_FALSE(clock.waitUntil(slot, deadline, never));
  EXPECT_GE(clock.now(), deadline);
  std::thread producer([&] {
    std::this_thread::sleep_for(50ms);
    go.store(true);
    clock.wake(slot);
  });
  const std::function<bool()> ready = [&] { return go.load(); };
  EXPECT_TRUE(clock.waitUntil(slot, clock.now() + star::Duration(5s), ready));
  producer.join();
  stopSignals.store(true);
  signaller.join();
  sigaction(SIGUSR1, &old, nullptr);
  EXPECT_GT(sent.load(), 50);
}

// A wait sleeps in the kernel whatever its deadline: a futex call that failed at once (a
// timeout it cannot take) would turn it into a busy loop.
TEST(WaitSlot, AWaitSleepsForNearFarAndEndlessDeadlines) {
  star::RealtimeClock clock;
  const star::Time near = clock.now() + star::Duration(100ms);
  const star::Time far = clock.now() + star::Duration(std::chrono::hours(24 * 365 * 100));
  for (const star::Time deadline :
       {near, far, star::kForever - star::Duration(1), star::kForever}) {
    star::WaitSlot slot;
    std::atomic<bool> go{false};
    const bool endsAtDeadline = deadline == near;
    std::thread producer([&] {
      std::this_thread::sleep_for(100ms);
      if (endsAtDeadline) return;
      go.store(true);
      clock.wake(slot);
    });
    const std::function<bool()> ready = [&] { return go.load(); };
    const double cpu0 = threadCpuSeconds();
    EXPECT_EQ(clock.waitUntil(slot, deadline, ready), !endsAtDeadline) << deadline.count();
    EXPECT_LT(threadCpuSeconds() - cpu0, 0.02)
        << "spun instead of sleeping, deadline " << deadline.count();
    producer.join();
  }
}

// --- activities ---------------------------------------------------------------------------

class Counter final : public star::SporadicActivity {
 public:
  explicit Counter(star::StarComponent& c) : SporadicActivity(c, "Counter") {
    registerSubscriber(in, [](star::VariantActivity* va) {
      auto* self = static_cast<Counter*>(va);
      int v = 0;
      while (self->in.read(v) == star::ReadResult::NewData) self->got.fetch_add(1);
    });
  }
  star::VSubscriber<int> in{"in", star::Semantics::queue(8)};
  std::atomic<int> got{0};
};

class CounterComponent final : public star::StarComponent {
 public:
  CounterComponent() { setName("C"); }
  Counter counter{*this};
};

// Publishers write as fast as they can while the component starts and stops over and over:
// every stop must end the thread within its bound (a stop lost in the storm would hang it).
TEST(WaitSlot, StopRacingAWakeStormEndsTheThreadEveryTime) {
  star::RealtimeClock clock;
  star::Runtime runtime{clock, startest::testLoader()};
  CounterComponent c;
  std::vector<std::unique_ptr<star::VPublisher<int>>> pubs;
  auto cfg = startest::cfgFromText(
      "<component name=\"C\"><activity name=\"Counter\"><subscribers>"
      "<subscriber name=\"in\" topic=\"storm\" semantics=\"queue(8)\"/>"
      "</subscribers></activity></component>");
  ASSERT_TRUE(c.configure(cfg, {}, runtime).ok());
  for (int i = 0; i < 2; ++i) {
    pubs.push_back(std::make_unique<star::VPublisher<int>>("p" + std::to_string(i)));
    pubs.back()->bind("storm", "inprocess");
    pubs.back()->setPath("test.p" + std::to_string(i));
    ASSERT_TRUE(runtime.inProcess().connect(*pubs.back()).ok());
  }
  std::atomic<bool> done{false};
  std::vector<std::thread> writers;
  for (auto& p : pubs)
    writers.emplace_back([&, pub = p.get()] {
      for (int v = 0; !done.load(); ++v) {
        pub->write(v);
        if (v % 64 == 0) std::this_thread::yield();
      }
    });
  int failedStops = 0;
  for (int round = 0; round < 300; ++round) {
    ASSERT_TRUE(c.start().ok());
    std::this_thread::sleep_for(std::chrono::microseconds(round % 7 * 150));
    if (!c.stop(1000ms).ok()) ++failedStops;
  }
  done.store(true);
  for (auto& w : writers) w.join();
  EXPECT_EQ(failedStops, 0);
  // However full the queue was at the last stop, the next run takes new samples.
  ASSERT_TRUE(c.start().ok());
  const int before = c.counter.got.load();
  pubs[0]->write(1);
  startest::waitUntil([&] { return c.counter.got.load() != before; }, 5s);
  EXPECT_EQ(c.counter.got.load(), before + 1);
  ASSERT_TRUE(c.stop(1000ms).ok());
  for (auto& p : pubs) runtime.inProcess().disconnect(*p);
  c.cleanup();
}

class Sleeper final : public star::PeriodicActivity {
 public:
  explicit Sleeper(star::StarComponent& c) : PeriodicActivity(c, "Sleeper", 3600.0) {}
  std::atomic<int> tasks{0};

 protected:
  Status updateHook(const Cycle& /*cycle*/) override {
    ++tasks;
    return Status::Ok();
  }
};

class SleeperComponent final : public star::StarComponent {
 public:
  SleeperComponent() { setName("S"); }
  Sleeper sleeper{*this};
};

// A periodic activity asleep for an hour-long period: stop wakes it at once.
TEST(WaitSlot, StopWakesAPeriodicActivityInItsLongSleep) {
  star::RealtimeClock clock;
  star::Runtime runtime{clock, startest::testLoader()};
  SleeperComponent c;
  ASSERT_TRUE(c.configure(startest::cfgFromText("<component name=\"S\"/>"), {}, runtime).ok());
  for (int round = 0; round < 50; ++round) {
    ASSERT_TRUE(c.start().ok());
    // Its first task runs at the start; then it sleeps for the period. (Polled finer than
    // startest::waitUntil does, so that the stop below lands at different moments of the
    // thread's way into its sleep.)
    const auto until = std::chrono::steady_clock::now() + 5s;
    while (c.sleeper.tasks.load() <= round && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(100us);
    ASSERT_EQ(c.sleeper.tasks.load(), round + 1);
    std::this_thread::sleep_for(std::chrono::microseconds(round % 5 * 300));
    ASSERT_TRUE(c.stop(1000ms).ok());  // a period is an hour: only the wake ends the sleep
  }
  c.cleanup();
}

class PastTimer final : public star::SporadicActivity {
 public:
  explicit PastTimer(star::StarComponent& c) : SporadicActivity(c, "Timer") {}
  std::atomic<int> fired{0};

 protected:
  Status startHook() override {
    startTimer(star::Duration(-1s), rearm());
    return Status::Ok();
  }

 private:
  Callback rearm() {
    return [](star::VariantActivity* va) {
      auto* self = static_cast<PastTimer*>(va);
      if (self->fired.fetch_add(1) < 3) self->startTimer(star::Duration(0), self->rearm());
    };
  }
};

class PastTimerComponent final : public star::StarComponent {
 public:
  PastTimerComponent() { setName("T"); }
  PastTimer timer{*this};
};

// A timer whose deadline has already passed (negative or zero delay) fires at once instead of
// sleeping on a deadline the kernel would refuse.
TEST(WaitSlot, ATimerDeadlineInThePastFiresAtOnce) {
  star::RealtimeClock clock;
  star::Runtime runtime{clock, startest::testLoader()};
  PastTimerComponent c;
  ASSERT_TRUE(c.configure(startest::cfgFromText("<component name=\"T\"/>"), {}, runtime).ok());
  ASSERT_TRUE(c.start().ok());
  startest::waitUntil([&] { return c.timer.fired.load() >= 4; }, 2s);
  EXPECT_EQ(c.timer.fired.load(), 4);
  ASSERT_TRUE(c.stop(1000ms).ok());
  c.cleanup();
}

}  // namespace
