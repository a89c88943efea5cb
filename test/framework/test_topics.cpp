// Topics and sporadic activities: order, thread, latest and queue(N) under a fast publisher.
#include <condition_variable>
#include <future>
#include <mutex>
#include <thread>

#include "TestSupport.hpp"

namespace {

using namespace std::chrono_literals;
using star::ReadResult;
using star::Status;

// A gate the callback waits on, so that the test decides exactly when the subscriber drains.
struct Gate {
  std::mutex m;
  std::condition_variable cv;
  bool open = false;
  void wait() {
    std::unique_lock<std::mutex> l(m);
    cv.wait(l, [&] { return open; });
  }
  void release() {
    {
      std::lock_guard<std::mutex> l(m);
      open = true;
    }
    cv.notify_all();
  }
};

class Recorder final : public star::SporadicActivity {
 public:
  explicit Recorder(star::StarComponent& c) : SporadicActivity(c, "Recorder") {
    registerSubscriber(a, [](star::VariantActivity* va) { static_cast<Recorder*>(va)->on('a'); });
    registerSubscriber(b, [](star::VariantActivity* va) { static_cast<Recorder*>(va)->on('b'); });
  }
  void on(char which) {
    int v = -1;
    const ReadResult r = (which == 'a' ? a : b).read(v);
    if (gate) gate->wait();  // after the read: the queue is empty while the callback waits
    std::lock_guard<std::mutex> l(m);
    events.emplace_back(which, r == ReadResult::NewData ? v : -1);
    threads.push_back(std::this_thread::get_id());
    done.notify_all();
  }
  bool waitForEvents(size_t n) {
    std::unique_lock<std::mutex> l(m);
    return done.wait_for(l, 5s, [&] { return events.size() >= n; });
  }
  star::VSubscriber<int> a{"a", star::Semantics::queue(8)};
  star::VSubscriber<int> b{"b", star::Semantics::queue(8)};
  Gate* gate = nullptr;
  std::mutex m;
  std::condition_variable done;
  std::vector<std::pair<char, int>> events;
  std::vector<std::thread::id> threads;
};

class RecorderComponent final : public star::StarComponent {
 public:
  RecorderComponent() { setName("R"); }
  Recorder rec{*this};
};

template <class ClockType>
struct BasicRig {
  ClockType clock;
  star::Runtime runtime{clock, startest::testLoader()};
  RecorderComponent c;
  star::VPublisher<int> pubA{"pubA"}, pubB{"pubB"};

  // semA and semB may carry more attributes: "queue(8)\" initial=\"last".
  void configure(const std::string& semA, const std::string& semB = "queue(8)",
                 const std::string& activityProperties = "") {
    auto cfg = startest::cfgFromText("<component name=\"R\"><activity name=\"Recorder\">" +
                                     activityProperties +
                                     "<subscribers>"
                                     "<subscriber name=\"a\" topic=\"ta\" semantics=\"" +
                                     semA +
                                     "\"/>"
                                     "<subscriber name=\"b\" topic=\"tb\" semantics=\"" +
                                     semB +
                                     "\"/>"
                                     "</subscribers></activity></component>");
    ASSERT_TRUE(c.configure(cfg, {}, runtime).ok());
    pubA.bind("ta", "inprocess");
    pubB.bind("tb", "inprocess");
    pubA.setPath("test.pubA");
    pubB.setPath("test.pubB");
    ASSERT_TRUE(runtime.inProcess().connect(pubA).ok());
    ASSERT_TRUE(runtime.inProcess().connect(pubB).ok());
  }
  ~BasicRig() {
    c.stop();
    runtime.inProcess().disconnect(pubA);
    runtime.inProcess().disconnect(pubB);
    c.cleanup();
  }
};
using Rig = BasicRig<star::RealtimeClock>;

TEST(Sporadic, CallbacksRunInArrivalOrderOnTheActivityThread) {
  Rig r;
  r.configure("queue(64)", "queue(64)");
  ASSERT_TRUE(r.c.start().ok());
  std::vector<std::pair<char, int>> sent;
  for (int i = 0; i < 60; ++i) {
    const bool toA = (i * 7) % 3 != 0;
    (toA ? r.pubA : r.pubB).write(i);
    sent.emplace_back(toA ? 'a' : 'b', i);
  }
  ASSERT_TRUE(r.c.rec.waitForEvents(60));
  std::lock_guard<std::mutex> l(r.c.rec.m);
  EXPECT_EQ(r.c.rec.events, sent);
  for (const auto& id : r.c.rec.threads) {
    EXPECT_NE(id, std::this_thread::get_id());
    EXPECT_EQ(id, r.c.rec.threads.front());
  }
}

TEST(Sporadic, SamplesBeforeStartAreNotReplayed) {
  Rig r;
  r.configure("queue(8)");
  r.pubA.write(1);
  r.pubA.write(2);
  ASSERT_TRUE(r.c.start().ok());
  r.pubA.write(3);
  ASSERT_TRUE(r.c.rec.waitForEvents(1));
  std::this_thread::sleep_for(20ms);
  std::lock_guard<std::mutex> l(r.c.rec.m);
  ASSERT_EQ(r.c.rec.events.size(), 1u);
  EXPECT_EQ(r.c.rec.events[0].second, 3);
}

// initial="last": the newest sample from before the start is there at the start, with its
// callback, and only that one; after a restart, the newest from while it was stopped.
TEST(Sporadic, InitialLastStartsWithTheNewestSampleFromBeforeTheStart) {
  Rig r;
  r.configure("queue(8)\" initial=\"last", "latest\" initial=\"last");
  r.pubA.write(1);
  r.pubA.write(2);
  r.pubB.write(10);
  r.pubB.write(11);
  ASSERT_TRUE(r.c.start().ok());
  ASSERT_TRUE(r.c.rec.waitForEvents(2));
  r.pubA.write(3);
  ASSERT_TRUE(r.c.rec.waitForEvents(3));
  ASSERT_TRUE(r.c.stop().ok());
  r.pubA.write(4);
  r.pubA.write(5);
  ASSERT_TRUE(r.c.start().ok());
  ASSERT_TRUE(r.c.rec.waitForEvents(4));
  std::this_thread::sleep_for(20ms);  // nothing else may come
  std::lock_guard<std::mutex> l(r.c.rec.m);
  const std::vector<std::pair<char, int>> expected = {{'a', 2}, {'b', 11}, {'a', 3}, {'a', 5}};
  EXPECT_EQ(r.c.rec.events, expected);
  EXPECT_EQ(r.c.rec.a.received(), 3u);  // 2, 3 and 5: a held sample counts once it is taken
}

// Samples accepted while running but not yet taken when the activity stops stay in the
// subscriber's queue, while the activity's event ring starts empty again: after the restart no
// event stands for them, and a full queue drops every new sample, so no callback ever runs.
TEST(Sporadic, ARestartAfterAStopWithAFullQueueStillRunsCallbacks) {
  Rig r;
  r.configure("queue(8)");
  Gate gate;
  r.c.rec.gate = &gate;
  ASSERT_TRUE(r.c.start().ok());
  r.pubA.write(0);
  // The callback for 0 holds at the gate (after its read); these fill the queue.
  std::this_thread::sleep_for(20ms);
  for (int i = 1; i <= 8; ++i) r.pubA.write(i);
  std::thread opener([&] {
    std::this_thread::sleep_for(50ms);  // stop is requested by then
    gate.release();
  });
  ASSERT_TRUE(r.c.stop().ok());
  opener.join();
  ASSERT_TRUE(r.c.rec.waitForEvents(1));
  ASSERT_TRUE(r.c.start().ok());
  r.pubA.write(100);
  EXPECT_TRUE(r.c.rec.waitForEvents(2))
      << "received " << r.c.rec.a.received() << ", dropped " << r.c.rec.a.dropped();
  std::lock_guard<std::mutex> l(r.c.rec.m);
  ASSERT_GE(r.c.rec.events.size(), 2u);
  EXPECT_EQ(r.c.rec.events[1], std::make_pair('a', 100)) << "a stale sample came first";
}

TEST(Semantics, QueueDropsExactlyWhatDoesNotFitAndNeverBlocksThePublisher) {
  Rig r;
  Gate gate;
  r.c.rec.gate = &gate;
  r.configure("queue(8)");
  ASSERT_TRUE(r.c.start().ok());
  // The first sample is taken by the callback, which then waits at the gate with the queue
  // empty; of the next 1000, 8 fit and 992 are dropped.
  r.pubA.write(0);
  while (r.c.rec.a.queued() != 0) std::this_thread::sleep_for(1ms);
  auto burst = std::async(std::launch::async, [&] {
    for (int i = 1; i <= 1000; ++i) r.pubA.write(i);
  });
  // The publisher finishes while the subscriber is still blocked: it never waited for it.
  ASSERT_EQ(burst.wait_for(5s), std::future_status::ready);
  EXPECT_EQ(r.c.rec.a.dropped(), 992u);
  EXPECT_EQ(r.c.rec.a.received(), 9u);
  gate.release();
  ASSERT_TRUE(r.c.rec.waitForEvents(9));
  std::this_thread::sleep_for(20ms);
  std::lock_guard<std::mutex> l(r.c.rec.m);
  ASSERT_EQ(r.c.rec.events.size(), 9u);  // one callback per accepted sample
  EXPECT_EQ(r.c.rec.events[0].second, 0);
  for (int i = 1; i <= 8; ++i) EXPECT_EQ(r.c.rec.events[size_t(i)].second, i);  // oldest kept
}

TEST(Semantics, LatestKeepsTheNewestValueAndCoalescesCallbacks) {
  Rig r;
  Gate gate;
  r.c.rec.gate = &gate;
  r.configure("latest");
  ASSERT_TRUE(r.c.start().ok());
  r.pubA.write(0);
  while (r.c.rec.a.queued() != 0) std::this_thread::sleep_for(1ms);  // callback took it
  for (int i = 1; i <= 1000; ++i) r.pubA.write(i);
  EXPECT_EQ(r.c.rec.a.dropped(), 0u);  // latest never drops: it overwrites
  gate.release();
  ASSERT_TRUE(r.c.rec.waitForEvents(2));
  std::this_thread::sleep_for(20ms);
  std::lock_guard<std::mutex> l(r.c.rec.m);
  ASSERT_EQ(r.c.rec.events.size(), 2u);  // one pending event stood for all 1000 writes
  EXPECT_EQ(r.c.rec.events[1].second, 1000);
}

TEST(Semantics, LatestReadReportsOldAndNoData) {
  star::VSubscriber<int> s("s", star::Semantics::latest());
  s.setActive(true);
  int v = 0;
  EXPECT_EQ(s.read(v), ReadResult::NoData);
  s.deliver(5);
  EXPECT_EQ(s.read(v), ReadResult::NewData);
  EXPECT_EQ(v, 5);
  EXPECT_EQ(s.read(v), ReadResult::OldData);
  EXPECT_EQ(v, 5);
}

TEST(Semantics, ParseAcceptsOnlyValidForms) {
  EXPECT_TRUE(star::Semantics::parse("latest").ok());
  auto q = star::Semantics::parse("queue(12)");
  ASSERT_TRUE(q.ok());
  EXPECT_EQ(q->depth, 12u);
  for (const char* bad : {"queue()", "queue(0)", "queue(-1)", "queue(1x)", "fifo", "queue(5"})
    EXPECT_FALSE(star::Semantics::parse(bad).ok()) << bad;
}

// SpinWindow: after a callback the thread polls instead of sleeping, so a sample that follows
// within the window is taken without a wake-up. Each sample is written once the previous
// callback has run and a pause later: the callback's notify wakes this thread, which on a busy
// machine tends to preempt the activity's thread before it has returned from the callback (a
// sample already queued then is no poll hit). The pause lets it return and start polling; it is
// far inside the window (1 s, the longest allowed). Tried under four and sixteen busy loops on
// two cores: docs/testing.md.
TEST(Sporadic, SpinWindowTakesTheNextSampleWhilePolling) {
  Rig r;
  r.configure("queue(64)", "queue(8)",
              "<properties><property name=\"SpinWindow\">1.0</property></properties>");
  ASSERT_TRUE(r.c.start().ok());
  for (int i = 0; i < 20; ++i) {
    r.pubA.write(i);
    ASSERT_TRUE(r.c.rec.waitForEvents(size_t(i) + 1));
    std::this_thread::sleep_for(50ms);
  }
  {
    std::lock_guard<std::mutex> l(r.c.rec.m);
    for (int i = 0; i < 20; ++i) EXPECT_EQ(r.c.rec.events[size_t(i)], std::make_pair('a', i));
  }
  // The first sample wakes a sleeping thread; each later one finds the thread polling, unless
  // the thread was preempted between recording the event and returning from the callback (the
  // sample is then already queued: not a poll hit), or kept off the processor for a second.
  EXPECT_GE(r.c.rec.spinHits(), 10u);
  // The thread is polling now; stop must end the poll, not wait the window out (the bound is
  // half the window).
  EXPECT_TRUE(r.c.stop(std::chrono::milliseconds(500)).ok());
}

TEST(Sporadic, WithoutSpinWindowTheThreadSleepsBetweenSamples) {
  Rig r;
  r.configure("queue(64)");
  ASSERT_TRUE(r.c.start().ok());
  for (int i = 0; i < 5; ++i) {
    r.pubA.write(i);
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(r.c.rec.waitForEvents(5));
  EXPECT_EQ(r.c.rec.spinHits(), 0u);
}

TEST(Sporadic, SpinWindowIsIgnoredOnTheSimulatedClock) {
  // A polling thread is busy, and a busy thread holds simulated time still: the activity must
  // sleep instead, or every thread waiting for time to pass would wait for the poll.
  BasicRig<star::SimulatedClock> r;
  r.configure("queue(8)", "queue(8)",
              "<properties><property name=\"SpinWindow\">1.0</property></properties>");
  ASSERT_TRUE(r.c.start().ok());
  // The test thread is not attached: if the activity polled, the second sample would land
  // inside its window and count as a hit.
  r.pubA.write(0);
  ASSERT_TRUE(r.c.rec.waitForEvents(1));
  std::this_thread::sleep_for(20ms);  // the callback has returned: the thread waits (or polls)
  r.pubA.write(1);
  ASSERT_TRUE(r.c.rec.waitForEvents(2));
  EXPECT_EQ(r.c.rec.spinHits(), 0u);
}

}  // namespace
