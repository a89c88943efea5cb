// The framework's steady state allocates nothing: a periodic activity's loop, a publish to an
// in-process subscriber (latest and queue(N)) of a message whose size does not change, and a
// sporadic activity's dispatch, each over 2000 cycles after a warm-up, with every allocation of
// the process counted (AllocationCounter.hpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "AllocationCounter.hpp"
#include "star/Component.hpp"

namespace {

using startest::realtime::AllocationCounter;
using startest::realtime::AllocationReport;
using startest::realtime::waitUntil;

constexpr uint64_t kWarmUp = 200;
constexpr uint64_t kCycles = 2000;

// A message like the arm's: fixed-size fields beside vectors and a string that keep their
// sizes from sample to sample (the string longer than any small-string buffer).
struct Sample {
  int64_t sequence = 0;
  std::array<double, 6> fixed{};
  std::vector<double> positions, velocities;
  std::string frame;
};

Sample sampleNumber(int64_t i) {
  Sample s;
  s.sequence = i;
  s.positions.assign(6, 0.1 * static_cast<double>(i));
  s.velocities.assign(6, 0.0);
  s.frame = "prob3_base_link_of_the_arm_" + std::to_string(i % 10);
  return s;
}

star::ComponentConfig cfgFromText(const std::string& xml) {
  auto cfg = star::parseComponentConfigText(xml, "realtime_test.xml");
  EXPECT_TRUE(cfg.ok()) << cfg.message();
  return cfg.ok() ? cfg.value() : star::ComponentConfig{};
}

star::PluginLoader noPlugins() { return star::PluginLoader(std::vector<std::string>{}); }

// ---- a periodic activity's loop

class Loop final : public star::PeriodicActivity {
 public:
  explicit Loop(star::StarComponent& c) : PeriodicActivity(c, "Loop", 0.0005) {}
  double sum = 0;

 protected:
  star::Status updateHook(const star::Cycle& /*cycle*/) override {
    sum += 1e-3;  // some work, none of it allocating
    return star::Status::Ok();
  }
};

class LoopComponent final : public star::StarComponent {
 public:
  LoopComponent() { setName("L"); }
  Loop loop{*this};
};

// Both overrun policies: a loaded machine overruns now and then, which runs overrunHook() and, on
// skip, the skipping arithmetic.
class PeriodicLoop : public ::testing::TestWithParam<const char*> {};

TEST_P(PeriodicLoop, AllocatesNothingInTheSteadyState) {
  star::RealtimeClock clock;
  star::Runtime runtime{clock, noPlugins()};
  LoopComponent c;
  ASSERT_TRUE(
      c.configure(cfgFromText(std::string("<component name=\"L\"><activity name=\"Loop\">"
                                          "<properties><property name=\"OverrunPolicy\">") +
                              GetParam() + "</property></properties></activity></component>"),
                  {}, runtime)
          .ok());
  ASSERT_TRUE(c.start().ok());
  ASSERT_TRUE(waitUntil([&] { return c.loop.cycles() >= kWarmUp; })) << "the loop does not run";
  AllocationCounter counter;
  counter.start();
  const uint64_t from = c.loop.cycles();
  const bool ran = waitUntil([&] { return c.loop.cycles() >= from + kCycles; });
  const uint64_t to = c.loop.cycles();
  const AllocationReport r = counter.stop();
  c.stop();
  c.cleanup();
  ASSERT_TRUE(ran) << "the loop stopped after " << to - from << " cycles";
  EXPECT_GE(to - from, kCycles);
  EXPECT_EQ(r.allocations, 0u) << r.describe() << " in " << to - from << " cycles";
  std::cout << "[ measured ] " << to - from << " cycles (" << c.loop.overruns()
            << " overruns in all): " << r.describe() << "\n";
}

INSTANTIATE_TEST_SUITE_P(OverrunPolicy, PeriodicLoop, ::testing::Values("skip", "catchup"));

// ---- a publish to an in-process subscriber, read by the subscriber's owner

class Reader final : public star::PeriodicActivity {
 public:
  explicit Reader(star::StarComponent& c) : PeriodicActivity(c, "Reader", 3600) {
    registerSubscriber(in);
  }
  star::VSubscriber<Sample> in{"in"};

 protected:
  star::Status updateHook(const star::Cycle& /*cycle*/) override { return star::Status::Ok(); }
};

class ReaderComponent final : public star::StarComponent {
 public:
  ReaderComponent() { setName("R"); }
  Reader reader{*this};
};

class Publish : public ::testing::TestWithParam<const char*> {};

TEST_P(Publish, ToAnInProcessSubscriberAllocatesNothing) {
  const std::string semantics = GetParam();
  star::RealtimeClock clock;
  star::Runtime runtime{clock, noPlugins()};
  ReaderComponent c;
  ASSERT_TRUE(c.configure(cfgFromText("<component name=\"R\"><activity name=\"Reader\">"
                                      "<subscribers><subscriber name=\"in\" topic=\"samples\" "
                                      "semantics=\"" +
                                      semantics + "\"/></subscribers></activity></component>"),
                          {}, runtime)
                  .ok());
  star::VPublisher<Sample> out("out");
  out.bind("samples", "inprocess");
  out.setPath("test.out");
  ASSERT_TRUE(runtime.inProcess().connect(out).ok());
  ASSERT_TRUE(c.start().ok());

  // Sent and received as the same objects every cycle, as a loop keeps its buffers.
  Sample sent = sampleNumber(0), got = sampleNumber(0);
  const size_t burst = semantics == "latest" ? 1 : 4;  // queue(8): half full, then drained
  int64_t next = 0, received = 0;
  auto cycle = [&] {
    for (size_t b = 0; b < burst; ++b) {
      sent.sequence = ++next;
      sent.positions[0] = static_cast<double>(next);
      out.write(sent);
    }
    while (c.reader.in.read(got) == star::ReadResult::NewData) ++received;
  };
  for (uint64_t i = 0; i < kWarmUp; ++i) cycle();
  AllocationCounter counter;
  counter.start();
  const int64_t receivedBefore = received;
  for (uint64_t i = 0; i < kCycles; ++i) cycle();
  const AllocationReport r = counter.stop();
  c.stop();
  runtime.inProcess().disconnect(out);
  c.cleanup();
  EXPECT_EQ(received - receivedBefore, static_cast<int64_t>(kCycles * burst));
  EXPECT_EQ(got.sequence, next);  // the last one arrived, whole
  EXPECT_EQ(got.positions[0], static_cast<double>(next));
  EXPECT_EQ(c.reader.in.dropped(), 0u);
  EXPECT_EQ(r.allocations, 0u) << r.describe();
}

INSTANTIATE_TEST_SUITE_P(Semantics, Publish, ::testing::Values("latest", "queue(8)"));

// ---- a sporadic activity's dispatch: a callback per sample, woken or polling

class Handler final : public star::SporadicActivity {
 public:
  explicit Handler(star::StarComponent& c) : SporadicActivity(c, "Handler") {
    registerSubscriber(in, [](star::VariantActivity* va) { static_cast<Handler*>(va)->on(); });
  }
  void on() {
    while (in.read(last) == star::ReadResult::NewData) handled.fetch_add(1);
  }
  star::VSubscriber<Sample> in{"in"};
  Sample last = sampleNumber(0);
  std::atomic<int64_t> handled{0};
};

class HandlerComponent final : public star::StarComponent {
 public:
  HandlerComponent() { setName("H"); }
  Handler handler{*this};
};

struct DispatchCase {
  const char* semantics;
  const char* spinWindow;  // s
};

void PrintTo(const DispatchCase& c, std::ostream* os) {
  *os << c.semantics << ", SpinWindow " << c.spinWindow << " s";
}

class Dispatch : public ::testing::TestWithParam<DispatchCase> {};

TEST_P(Dispatch, OfASporadicActivityAllocatesNothing) {
  const DispatchCase& p = GetParam();
  star::RealtimeClock clock;
  star::Runtime runtime{clock, noPlugins()};
  HandlerComponent c;
  const std::string cfg = std::string("<component name=\"H\"><activity name=\"Handler\">") +
                          "<properties><property name=\"SpinWindow\">" + p.spinWindow +
                          "</property></properties><subscribers><subscriber name=\"in\" "
                          "topic=\"samples\" semantics=\"" +
                          p.semantics + "\"/></subscribers></activity></component>";
  ASSERT_TRUE(c.configure(cfgFromText(cfg), {}, runtime).ok());
  star::VPublisher<Sample> out("out");
  out.bind("samples", "inprocess");
  out.setPath("test.out");
  ASSERT_TRUE(runtime.inProcess().connect(out).ok());
  ASSERT_TRUE(c.start().ok());

  Sample sent = sampleNumber(0);
  int64_t next = 0;
  // One sample at a time, each handled before the next: every one is a dispatch.
  auto cycle = [&] {
    sent.sequence = ++next;
    out.write(sent);
    return waitUntil([&] { return c.handler.handled.load() >= next; });
  };
  for (uint64_t i = 0; i < kWarmUp; ++i) ASSERT_TRUE(cycle()) << "no callback for " << next;
  AllocationCounter counter;
  counter.start();
  const uint64_t callbacksBefore = c.handler.callbacks();
  bool allHandled = true;
  for (uint64_t i = 0; i < kCycles && allHandled; ++i) allHandled = cycle();
  const uint64_t callbacks = c.handler.callbacks() - callbacksBefore;
  const AllocationReport r = counter.stop();
  c.stop();
  runtime.inProcess().disconnect(out);
  c.cleanup();
  ASSERT_TRUE(allHandled) << "no callback for sample " << next;
  EXPECT_GE(callbacks, kCycles);
  EXPECT_EQ(c.handler.last.sequence, next);
  EXPECT_EQ(r.allocations, 0u) << r.describe() << " in " << callbacks << " callbacks";
}

INSTANTIATE_TEST_SUITE_P(
    SemanticsAndSpin, Dispatch,
    ::testing::Values(DispatchCase{"latest", "0"}, DispatchCase{"queue(8)", "0"},
                      DispatchCase{"latest", "0.001"}, DispatchCase{"queue(8)", "0.001"}),
    [](const ::testing::TestParamInfo<DispatchCase>& info) {
      return std::string(info.param.semantics[0] == 'l' ? "Latest" : "Queue") +
             (info.param.spinWindow[0] == '0' && info.param.spinWindow[1] == '\0' ? "Sleeping"
                                                                                  : "Polling");
    });

// Keeps the compiler from removing an allocation whose memory is never used.
void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

// The counter itself: it sees what it must, from any thread, and an Uncounted scope exempts.
TEST(AllocationCounterSelfTest, CountsOperatorNewAndMallocOfEveryThread) {
  AllocationCounter counter;
  counter.start();
  {
    auto p = std::make_unique<std::array<char, 100>>();
    escape(p.get());
  }
  std::thread([] {
    std::vector<double> v(1000);
    escape(v.data());
  }).join();
  {
    startest::realtime::Uncounted exempt;
    std::vector<double> notCounted(10);
    escape(notCounted.data());
  }
  const AllocationReport r = counter.stop();
  EXPECT_GE(r.allocations, 2u) << r.describe();  // the array, the vector (and the thread's own)
  EXPECT_GE(r.deallocations, 2u);
  EXPECT_EQ(r.firstSizes[0], 100u);
  if (AllocationCounter::countsMalloc()) {
    counter.start();
    void* raw = std::malloc(48);
    escape(raw);
    std::free(raw);
    const AllocationReport m = counter.stop();
    EXPECT_EQ(m.allocations, 1u) << m.describe();
    EXPECT_EQ(m.firstSizes[0], 48u);
  }
  counter.start();
  const AllocationReport none = counter.stop();
  EXPECT_EQ(none.allocations, 0u) << none.describe();
}

}  // namespace
