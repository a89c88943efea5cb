// Topic latency and throughput, and periodic wake-up jitter: STAR's in-process topics and
// PeriodicActivity side by side with roscpp over a real ROS master (publisher and subscriber
// in two processes on loopback) and a plain ros::Rate loop, in the same run.
// Needs ROS_MASTER_URI pointing at a running rosmaster (scripts/bench.sh starts one).
// Run: scripts/bench.sh (see docs/performance.md).
#include <benchmark/benchmark.h>
#include <linux/futex.h>
#include <ros/ros.h>
#include <std_msgs/UInt64.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <climits>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "star/Component.hpp"
#include "star/Plugin.hpp"
#include "star/manipulation_msgs/JointState.hpp"

namespace {

using namespace std::chrono_literals;

int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// Median, p99 and count of `us` as counters named prefix + median_us, p99_us, samples.
void report(benchmark::State& state, std::vector<double> us, const std::string& prefix = "") {
  std::sort(us.begin(), us.end());
  if (us.empty()) return;
  state.counters[prefix + "median_us"] = us[us.size() / 2];
  state.counters[prefix + "p99_us"] = us[us.size() * 99 / 100];
  state.counters[prefix + "samples"] = double(us.size());
}

constexpr int kLatencyMessages = 2000;
constexpr auto kLatencyGap = 1ms;  // one message per millisecond: latency, not queueing
constexpr int kThroughputMessages = 100000;

// --- STAR in-process -----------------------------------------------------------------------
class Receiver final : public star::SporadicActivity {
 public:
  explicit Receiver(star::StarComponent& c) : SporadicActivity(c, "Receiver") {
    registerSubscriber(in, [](star::VariantActivity* va) {
      auto* self = static_cast<Receiver*>(va);
      int64_t sent = 0;
      while (self->in.read(sent) == star::ReadResult::NewData) {
        self->latencyUs.push_back(double(monotonicNs() - sent) / 1000.0);
        self->count.fetch_add(1);
      }
    });
  }
  star::VSubscriber<int64_t> in{"in", star::Semantics::queue(100000)};
  std::vector<double> latencyUs;
  std::atomic<int> count{0};
};
class ReceiverComponent final : public star::StarComponent {
 public:
  ReceiverComponent() { setName("R"); }
  Receiver r{*this};
};

struct StarRig {
  star::RealtimeClock clock;
  star::Runtime runtime{clock, star::PluginLoader({})};
  ReceiverComponent c;
  star::VPublisher<int64_t> out{"out"};
  // spinWindow: the receiver's SpinWindow property (s); 0 = it sleeps between samples.
  explicit StarRig(double spinWindow = 0.0) {
    auto cfg = star::parseComponentConfigText(
        "<component name=\"R\"><activity name=\"Receiver\"><properties>"
        "<property name=\"SpinWindow\">" +
            std::to_string(spinWindow) + "</property></properties></activity></component>",
        "bench");
    c.configure(cfg.value(), {}, runtime);
    out.bind("in", "inprocess");
    out.setPath("bench.out");
    runtime.inProcess().connect(out);
    c.start();
    c.r.latencyUs.reserve(kThroughputMessages);
  }
  ~StarRig() {
    c.stop();
    runtime.inProcess().disconnect(out);
    c.cleanup();
  }
};

void starLatency(benchmark::State& state, double spinWindow) {
  for (auto _ : state) {
    StarRig rig(spinWindow);
    for (int i = 0; i < kLatencyMessages; ++i) {
      rig.out.write(monotonicNs());
      std::this_thread::sleep_for(kLatencyGap);
    }
    while (rig.c.r.count < kLatencyMessages) std::this_thread::sleep_for(1ms);
    report(state, rig.c.r.latencyUs);
    state.counters["spin_hits"] = double(rig.c.r.spinHits());
  }
}
// The default: the receiver's thread sleeps between samples, each one wakes it.
void BM_StarTopicLatency(benchmark::State& state) { starLatency(state, 0.0); }
BENCHMARK(BM_StarTopicLatency)->Iterations(1)->Unit(benchmark::kMillisecond);
// SpinWindow 5 ms, longer than the 1 ms between samples: the receiver polls all the time
// (a core busy) and is never woken.
void BM_StarTopicLatencySpin(benchmark::State& state) { starLatency(state, 0.005); }
BENCHMARK(BM_StarTopicLatencySpin)->Iterations(1)->Unit(benchmark::kMillisecond);

// The floor of any blocking hand-off on this machine: a bare mutex + condition variable, the
// receiving thread asleep between samples, as STAR's default is. No framework in it.
class BareHandOff {
 public:
  explicit BareHandOff(size_t messages) : messages_(messages) {
    pending_.reserve(messages);
    latencyUs_.reserve(messages);
    receiver_ = std::thread([this] {
      size_t taken = 0;
      std::unique_lock<std::mutex> lock(m_);
      while (latencyUs_.size() < messages_) {
        cv_.wait(lock, [&] { return pending_.size() > taken; });
        while (taken < pending_.size())
          latencyUs_.push_back(double(monotonicNs() - pending_[taken++]) / 1e3);
      }
    });
  }
  ~BareHandOff() {
    if (receiver_.joinable()) receiver_.join();
  }
  void send() {
    {
      std::lock_guard<std::mutex> lock(m_);
      pending_.push_back(monotonicNs());
    }
    cv_.notify_one();
  }
  // After all `messages` were sent: waits for the receiver to take them, gives their latencies.
  const std::vector<double>& finish() {
    receiver_.join();
    return latencyUs_;
  }

 private:
  const size_t messages_;
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<int64_t> pending_;  // a queue, so that a late receiver loses nothing
  std::vector<double> latencyUs_;
  std::thread receiver_;
};

// The same hand-off on a bare futex (what STAR's realtime clock waits on): the receiver
// sleeps on a counter the sender bumps, and the sender calls the kernel only while the receiver
// sleeps. STAR's ratio to it is STAR's own share of the path, with the primitive factored out.
class BareFutexHandOff {
 public:
  explicit BareFutexHandOff(size_t messages) : stamps_(messages) {
    latencyUs_.reserve(messages);
    receiver_ = std::thread([this] {
      uint32_t taken = 0;
      while (latencyUs_.size() < stamps_.size()) {
        sleepers_.store(1);
        if (sent_.load() == taken)
          syscall(SYS_futex, reinterpret_cast<uint32_t*>(&sent_), FUTEX_WAIT_PRIVATE, taken,
                  nullptr, nullptr, 0);
        sleepers_.store(0);
        for (const uint32_t sent = sent_.load(); taken < sent; ++taken)
          latencyUs_.push_back(double(monotonicNs() - stamps_[taken]) / 1e3);
      }
    });
  }
  ~BareFutexHandOff() {
    if (receiver_.joinable()) receiver_.join();
  }
  void send() {
    stamps_[next_] = monotonicNs();
    sent_.store(uint32_t(++next_));  // publishes the stamp
    if (sleepers_.load())
      syscall(SYS_futex, reinterpret_cast<uint32_t*>(&sent_), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr,
              nullptr, 0);
  }
  const std::vector<double>& finish() {
    receiver_.join();
    return latencyUs_;
  }

 private:
  std::vector<int64_t> stamps_;  // written by the sender before sent_ counts them
  size_t next_ = 0;
  std::atomic<uint32_t> sent_{0};
  std::atomic<uint32_t> sleepers_{0};
  std::vector<double> latencyUs_;
  std::thread receiver_;
};

void BM_BareCondvarHandOffLatency(benchmark::State& state) {
  for (auto _ : state) {
    BareHandOff bare(kLatencyMessages);
    for (int i = 0; i < kLatencyMessages; ++i) {
      bare.send();
      std::this_thread::sleep_for(kLatencyGap);
    }
    report(state, bare.finish());
  }
}
BENCHMARK(BM_BareCondvarHandOffLatency)->Iterations(1)->Unit(benchmark::kMillisecond);

// STAR's default against both bare hand-offs in one run, their messages taking turns a third
// of a millisecond apart (each receiver still gets one per millisecond), so that the host's
// bursts of noise fall on all three alike. (Blocks of 100 messages each put the first message
// of every block, after 100 ms of sleep, at the p99; taking turns by the message has no such
// edge.) The ratio to the condition variable is issue 15's goal; the ratio to the futex is
// STAR's own share, the wake-up primitive being the same.
void BM_TopicLatencyStarVsBareCondvar(benchmark::State& state) {
  for (auto _ : state) {
    StarRig rig;
    BareHandOff condvar(kLatencyMessages);
    BareFutexHandOff futex(kLatencyMessages);
    const auto third = std::chrono::microseconds(kLatencyGap) / 3;
    for (int i = 0; i < kLatencyMessages; ++i) {
      rig.out.write(monotonicNs());
      std::this_thread::sleep_for(third);
      condvar.send();
      std::this_thread::sleep_for(third);
      futex.send();
      std::this_thread::sleep_for(third);
    }
    while (rig.c.r.count < kLatencyMessages) std::this_thread::sleep_for(1ms);
    std::vector<double> starUs = rig.c.r.latencyUs, condvarUs = condvar.finish(),
                        futexUs = futex.finish();
    for (auto* us : {&starUs, &condvarUs, &futexUs}) std::sort(us->begin(), us->end());
    auto at = [](const std::vector<double>& us, size_t percent) {
      return us[us.size() * percent / 100];
    };
    report(state, starUs, "star_");
    report(state, condvarUs, "condvar_");
    report(state, futexUs, "futex_");
    state.counters["median_ratio"] = at(starUs, 50) / at(condvarUs, 50);
    state.counters["p99_ratio"] = at(starUs, 99) / at(condvarUs, 99);
    state.counters["futex_median_ratio"] = at(starUs, 50) / at(futexUs, 50);
  }
}
BENCHMARK(BM_TopicLatencyStarVsBareCondvar)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_StarTopicThroughput(benchmark::State& state) {
  for (auto _ : state) {
    StarRig rig;
    const int64_t t0 = monotonicNs();
    for (int i = 0; i < kThroughputMessages; ++i) {
      rig.out.write(monotonicNs());
      while (rig.c.r.in.queued() > 50000) std::this_thread::yield();  // keep none dropped
    }
    while (rig.c.r.count < kThroughputMessages) std::this_thread::sleep_for(100us);
    const double s = double(monotonicNs() - t0) * 1e-9;
    state.counters["msgs_per_s"] = kThroughputMessages / s;
    state.counters["dropped"] = double(rig.c.r.in.dropped());
  }
}
BENCHMARK(BM_StarTopicThroughput)->Iterations(1)->Unit(benchmark::kMillisecond);

// --- roscpp, subscriber in a child process -----------------------------------------------
// The subscriber process (bench_topics --subscriber FD N): receives N messages, measures each
// one's latency and writes the numbers to FD.
int subscriberMain(int fd, int messages) {
  int argc = 0;
  ros::init(argc, nullptr, "star_bench_sub",
            ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  ros::NodeHandle nh;
  std::vector<double> us;
  us.reserve(size_t(messages));
  int64_t first = 0, last = 0;
  auto sub = nh.subscribe<std_msgs::UInt64>(
      "/star_bench", size_t(messages),
      [&](const std_msgs::UInt64::ConstPtr& m) {
        const int64_t now = monotonicNs();
        if (us.empty()) first = int64_t(m->data);
        last = now;
        us.push_back(double(now - int64_t(m->data)) / 1000.0);
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  const auto until = std::chrono::steady_clock::now() + 60s;
  while (int(us.size()) < messages && std::chrono::steady_clock::now() < until)
    ros::spinOnce(), std::this_thread::sleep_for(50us);
  const double span = double(last - first) * 1e-9;
  const int n = int(us.size());
  if (write(fd, &n, sizeof n) < 0 || write(fd, &span, sizeof span) < 0 ||
      write(fd, us.data(), us.size() * sizeof(double)) < 0)
    return 1;
  return 0;
}

// What a subscriber process wrote to `fd`: the count, the span in s, the latencies in us.
std::vector<double> readLatencies(int fd, double& seconds) {
  int n = 0;
  std::vector<double> us;
  if (read(fd, &n, sizeof n) == sizeof n && read(fd, &seconds, sizeof seconds) > 0) {
    us.resize(size_t(n));
    size_t got = 0;
    while (got < us.size() * sizeof(double)) {
      const ssize_t r =
          read(fd, reinterpret_cast<char*>(us.data()) + got, us.size() * sizeof(double) - got);
      if (r <= 0) break;
      got += size_t(r);
    }
  }
  return us;
}

// This program again as the subscriber (`flag` FD N), writing to fd[1]; the parent keeps fd[0].
pid_t spawnSubscriber(const char* flag, int messages, int fd[2]) {
  if (pipe(fd) != 0) return -1;
  const pid_t child = fork();
  if (child == 0) {
    close(fd[0]);
    const std::string out = std::to_string(fd[1]), n = std::to_string(messages);
    execl("/proc/self/exe", "bench_topics", flag, out.c_str(), n.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fd[1]);
  return child;
}

// The subscriber runs in a fresh process: a fork after ros::init would inherit a dead roscpp.
std::vector<double> rosRun(int messages, bool paced, double& seconds) {
  int fd[2];
  const pid_t child = spawnSubscriber("--subscriber", messages, fd);
  if (child < 0) return {};
  int argc = 0;
  if (!ros::isInitialized())
    ros::init(argc, nullptr, "star_bench_pub",
              ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<std_msgs::UInt64>("/star_bench", size_t(messages));
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (pub.getNumSubscribers() == 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(10ms);
  std::this_thread::sleep_for(200ms);  // let the connection settle
  std_msgs::UInt64 msg;
  for (int i = 0; i < messages; ++i) {
    msg.data = uint64_t(monotonicNs());
    pub.publish(msg);
    if (paced) std::this_thread::sleep_for(kLatencyGap);
  }
  std::vector<double> us = readLatencies(fd[0], seconds);
  close(fd[0]);
  waitpid(child, nullptr, 0);
  return us;
}

// A two-process run (messages, paced, the span in s) -> the latencies in us.
using TwoProcessRun = std::vector<double> (*)(int, bool, double&);

void latencyRun(benchmark::State& state, TwoProcessRun run, const char* error) {
  for (auto _ : state) {
    double s = 0;
    auto us = run(kLatencyMessages, true, s);
    if (us.empty()) state.SkipWithError(error);
    report(state, us);
  }
}

void throughputRun(benchmark::State& state, TwoProcessRun run, const char* error) {
  for (auto _ : state) {
    double s = 0;
    auto us = run(kThroughputMessages, false, s);
    if (us.empty()) state.SkipWithError(error);
    state.counters["msgs_per_s"] = s > 0 ? double(us.size()) / s : 0;
    state.counters["received"] = double(us.size());
  }
}

void BM_RoscppTopicLatency(benchmark::State& state) {
  latencyRun(state, rosRun, "no ROS master? (start one: scripts/bench.sh)");
}
BENCHMARK(BM_RoscppTopicLatency)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_RoscppTopicThroughput(benchmark::State& state) {
  throughputRun(state, rosRun, "no ROS master? (start one: scripts/bench.sh)");
}
BENCHMARK(BM_RoscppTopicThroughput)->Iterations(1)->Unit(benchmark::kMillisecond);

// --- STAR's DDS transport, subscriber in a child process -----------------------------------
// A joint state of the P-Rob 3's size (6 joints) from a VPublisher on transport dds to a
// VSubscriber on it in another process, as the driver's joint_states reach a view: the time
// of sending travels in positions[0] (CLOCK_MONOTONIC ns, exact in a double). Cyclone on
// loopback without multicast (cfg/dds/cyclonedds-localhost.xml) unless CYCLONEDDS_URI says
// otherwise: no benchmark traffic leaves the machine.
namespace mm = star::manipulation_msgs;

std::shared_ptr<star::Transport> ddsTransport() {
  setenv("CYCLONEDDS_URI", "file://" STAR_SOURCE_DIR "/cfg/dds/cyclonedds-localhost.xml", 0);
  star::PluginLoader loader({STAR_BUILD_LIB_DIR});
  auto t = loader.create<star::Transport>("star_transport_dds");
  return t ? t.value() : nullptr;
}

class DdsLatencyListener final : public star::SampleListener {
 public:
  explicit DdsLatencyListener(star::VSubscriber<mm::JointState>& in) : in_(in) {}
  void onSample(star::SubscriberBase&) override {
    mm::JointState s;
    while (in_.read(s) == star::ReadResult::NewData) {
      const int64_t now = monotonicNs();
      std::lock_guard<std::mutex> lock(mutex);
      if (us.empty()) first = int64_t(s.positions[0]);
      last = now;
      us.push_back(double(now - int64_t(s.positions[0])) / 1000.0);
    }
  }
  std::mutex mutex;
  std::vector<double> us;
  int64_t first = 0, last = 0;

 private:
  star::VSubscriber<mm::JointState>& in_;
};

// bench_topics --dds-subscriber FD N: receives N joint states, writes the latencies to FD.
int ddsSubscriberMain(int fd, int messages) {
  auto transport = ddsTransport();
  if (!transport) return 1;
  star::VSubscriber<mm::JointState> in("joint_states", star::Semantics::queue(size_t(messages)));
  in.bind("star_bench_joint_states", "dds");
  DdsLatencyListener listener(in);
  in.setListener(&listener);
  in.setActive(true);
  if (!transport->connect(in)) return 1;
  const auto until = std::chrono::steady_clock::now() + 60s;
  size_t n = 0;
  while (n < size_t(messages) && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(10ms);
    std::lock_guard<std::mutex> lock(listener.mutex);
    n = listener.us.size();
  }
  transport->disconnect(in);
  std::lock_guard<std::mutex> lock(listener.mutex);
  const double span = double(listener.last - listener.first) * 1e-9;
  const int count = int(listener.us.size());
  if (write(fd, &count, sizeof count) < 0 || write(fd, &span, sizeof span) < 0 ||
      write(fd, listener.us.data(), listener.us.size() * sizeof(double)) < 0)
    return 1;
  return 0;
}

std::vector<double> ddsRun(int messages, bool paced, double& seconds) {
  auto transport = ddsTransport();
  if (!transport) return {};
  int fd[2];
  const pid_t child = spawnSubscriber("--dds-subscriber", messages, fd);
  if (child < 0) return {};
  star::VPublisher<mm::JointState> pub("joint_states");
  pub.bind("star_bench_joint_states", "dds");
  std::vector<double> us;
  if (transport->connect(pub)) {
    const auto until = std::chrono::steady_clock::now() + 20s;
    while (pub.subscriberCount() == 0 && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(10ms);
    std::this_thread::sleep_for(200ms);  // let the reader find the writer too
    mm::JointState s{0,
                     {"j1", "j2", "j3", "j4", "j5", "j6"},
                     std::vector<double>(6, 0.5),
                     std::vector<double>(6, 0.0)};
    for (int i = 0; i < messages; ++i) {
      s.positions[0] = double(monotonicNs());
      pub.write(s);
      if (paced) std::this_thread::sleep_for(kLatencyGap);
    }
    us = readLatencies(fd[0], seconds);
    transport->disconnect(pub);
  }
  close(fd[0]);
  waitpid(child, nullptr, 0);
  return us;
}

void BM_StarDdsTopicLatency(benchmark::State& state) {
  latencyRun(state, ddsRun, "the dds transport did not run");
}
BENCHMARK(BM_StarDdsTopicLatency)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_StarDdsTopicThroughput(benchmark::State& state) {
  throughputRun(state, ddsRun, "the dds transport did not run");
}
BENCHMARK(BM_StarDdsTopicThroughput)->Iterations(1)->Unit(benchmark::kMillisecond);

// --- Wake-up jitter at 1 kHz, 10 s each -----------------------------------------------------
// The host's noise comes in bursts of seconds; to give both the same share of it, STAR and
// ros::Rate run in alternating blocks of 1 s, 10 blocks each, in one benchmark.
constexpr int kJitterBlocks = 10;
constexpr int kJitterBlockCycles = 1000;

struct Wakeups {
  std::vector<double> lateUs;   // wake-up time minus the deadline aimed at
  std::vector<int64_t> wakeNs;  // CLOCK_MONOTONIC at each wake-up
  std::vector<double> intervalDevUs;
  void reserve(size_t n) {
    lateUs.reserve(n);
    wakeNs.reserve(n);
    intervalDevUs.reserve(n);
  }
  // Intervals only within a block: the gap between two blocks is not a period.
  void endBlock(size_t blockStart) {
    for (size_t i = blockStart + 1; i < wakeNs.size(); ++i)
      intervalDevUs.push_back(std::fabs(double(wakeNs[i] - wakeNs[i - 1]) / 1000.0 - 1000.0));
  }
  void report(benchmark::State& state, const std::string& prefix) const {
    ::report(state, lateUs, prefix + "late_");
    ::report(state, intervalDevUs, prefix + "interval_dev_");
  }
};

class Waker final : public star::PeriodicActivity {
 public:
  explicit Waker(star::StarComponent& c) : PeriodicActivity(c, "Waker", 0.001) {}
  Wakeups* out = nullptr;
  int limit = 0;

 protected:
  // Wake-up lateness against the deadline this cycle was released for.
  star::Status updateHook(const star::Cycle& /*cycle*/) override {
    if (int(out->lateUs.size()) >= limit) return star::Status::Ok();
    out->wakeNs.push_back(monotonicNs());
    out->lateUs.push_back(double((clock().now() - currentDeadline()).count()) / 1000.0);
    return star::Status::Ok();
  }
};
class WakerComponent final : public star::StarComponent {
 public:
  WakerComponent() { setName("W"); }
  Waker w{*this};
};

// One block of a STAR PeriodicActivity on the real-time clock (absolute steady_clock deadlines).
void starBlock(Wakeups& out) {
  star::RealtimeClock clock;
  star::Runtime runtime(clock, star::PluginLoader({}));
  WakerComponent c;
  const size_t from = out.lateUs.size();
  c.w.out = &out;
  c.w.limit = int(from) + kJitterBlockCycles;
  c.configure(star::parseComponentConfigText("<component name=\"W\"/>", "bench").value(), {},
              runtime);
  c.start();
  while (int(out.lateUs.size()) < c.w.limit) std::this_thread::sleep_for(5ms);
  c.stop();
  c.cleanup();
  out.endBlock(from);
}

// One block of a plain ros::Rate loop in a node. Lateness against the time ros::Rate aims at,
// tracked with its own rule: the next deadline is one period after the last, unless a cycle
// came more than a whole period late, when it starts again from the time sleep() was called
// (ros/rate.cpp).
void rosRateBlock(Wakeups& out) {
  const size_t from = out.lateUs.size();
  const ros::Duration period(0.001);
  ros::Rate rate(1000.0);
  ros::Time target = ros::Time::now() + period;  // rate's own start is a few ns earlier
  for (int i = 0; i < kJitterBlockCycles; ++i) {
    const ros::Time called = ros::Time::now();
    const bool met = rate.sleep();
    const ros::Time now = ros::Time::now();
    out.wakeNs.push_back(monotonicNs());
    out.lateUs.push_back((now - target).toSec() * 1e6);
    target = (!met && called > target + period) ? called + period : target + period;
  }
  out.endBlock(from);
}

void BM_PeriodicJitter1kHzStarVsRosRate(benchmark::State& state) {
  for (auto _ : state) {
    int argc = 0;
    if (!ros::isInitialized())
      ros::init(argc, nullptr, "star_bench_rate",
                ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
    ros::NodeHandle nh;  // a node, as a ros::Rate loop runs in one (this also starts ros::Time)
    Wakeups star, ros;
    star.reserve(kJitterBlocks * kJitterBlockCycles);
    ros.reserve(kJitterBlocks * kJitterBlockCycles);
    for (int b = 0; b < kJitterBlocks; ++b) {
      starBlock(star);
      rosRateBlock(ros);
    }
    star.report(state, "star_");
    ros.report(state, "ros_");
  }
}
BENCHMARK(BM_PeriodicJitter1kHzStarVsRosRate)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--subscriber")
    return subscriberMain(std::atoi(argv[2]), std::atoi(argv[3]));
  if (argc == 4 && std::string(argv[1]) == "--dds-subscriber")
    return ddsSubscriberMain(std::atoi(argv[2]), std::atoi(argv[3]));
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
