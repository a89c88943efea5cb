// The web view does not disturb the control loop: ArmDriver (simulated arm) and WebView in one
// process on the real-time clock, as prob3_sim_view.xml deploys them, with a probe periodic
// activity at the driver's period (10 ms) measuring its wake-up lateness, in blocks with no page
// and with two pages streaming /api/events (plain HTTP clients, cpp-httplib, reading every byte)
// interleaved in the same run. The ratio of the p99s is the number to read.
// Run: scripts/bench.sh (see docs/performance.md).
#include <arpa/inet.h>
#include <benchmark/benchmark.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

#include "star/Deployment.hpp"

namespace {

using namespace std::chrono_literals;
constexpr int kRounds = 10;
constexpr auto kBlock = 2s;

double p99(std::vector<double> us) {
  if (us.empty()) return 0;
  std::sort(us.begin(), us.end());
  return us[us.size() * 99 / 100];
}

class Probe final : public star::PeriodicActivity {
 public:
  explicit Probe(star::StarComponent& c) : PeriodicActivity(c, "Probe", 0.01) {}
  std::vector<double>* out = nullptr;  // written by the probe's thread only while it runs

 protected:
  star::Status updateHook(const star::Cycle& /*cycle*/) override {
    out->push_back(double((clock().now() - currentDeadline()).count()) / 1000.0);
    return star::Status::Ok();
  }
};
class ProbeComponent final : public star::StarComponent {
 public:
  ProbeComponent() { setName("Probe"); }
  Probe probe{*this};
};

// One block of the probe's lateness, appended to `out`.
void probeBlock(star::Runtime& runtime, std::vector<double>& out) {
  ProbeComponent c;
  c.probe.out = &out;
  c.configure(star::parseComponentConfigText("<component name=\"Probe\"/>", "bench").value(), {},
              runtime);
  c.start();
  std::this_thread::sleep_for(kBlock);
  c.stop();
  c.cleanup();
}

int freeLoopbackPort() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(s);
  return ntohs(a.sin_port);
}

// A page without a browser: reads the event stream until told to stop.
class StreamingClient {
 public:
  explicit StreamingClient(int port) {
    thread_ = std::thread([this, port] {
      httplib::Client cli("127.0.0.1", port);
      cli.set_read_timeout(5, 0);
      cli.Get("/api/events", [this](const char*, size_t n) {
        bytes_.fetch_add(n);
        return running_.load();
      });
    });
  }
  ~StreamingClient() {
    running_ = false;
    thread_.join();
  }
  uint64_t bytes() const { return bytes_.load(); }

 private:
  std::atomic<bool> running_{true};
  std::atomic<uint64_t> bytes_{0};
  std::thread thread_;
};

void BM_DriverLatenessWithTwoStreamingPages(benchmark::State& state) {
  if (!std::getenv("STAR_CFG_PATH")) {
    state.SkipWithError("STAR_CFG_PATH is not set: source env-star.sh");
    return;
  }
  for (auto _ : state) {
    star::RealtimeClock clock;
    star::Runtime runtime(clock, star::PluginLoader({STAR_BUILD_LIB_DIR}));
    auto spec = star::parseDeployment(STAR_SOURCE_DIR "/cfg/deployments/prob3_sim_view.xml");
    if (!spec) return state.SkipWithError(spec.message().c_str());
    const int port = freeLoopbackPort();
    std::vector<star::Override> sets;
    for (const std::string& s : {"WebView.Port=" + std::to_string(port),
                                 std::string("WebView.Token=bench-token-0123456789")})
      sets.push_back(star::parseOverride(s).value());
    star::Deployment deployment(runtime);
    if (star::Status s = deployment.load(spec.value(), sets); !s)
      return state.SkipWithError(s.message().c_str());
    if (star::Status s = deployment.start(); !s) return state.SkipWithError(s.message().c_str());
    std::this_thread::sleep_for(1s);
    std::vector<double> quiet, streaming;
    uint64_t bytes = 0;
    for (int r = 0; r < kRounds; ++r) {
      probeBlock(runtime, quiet);
      StreamingClient a(port), b(port);
      std::this_thread::sleep_for(200ms);  // both connected and streaming
      probeBlock(runtime, streaming);
      bytes += a.bytes() + b.bytes();
    }
    deployment.stop();
    const double without = p99(quiet), with = p99(streaming);
    state.counters["late_p99_us_no_page"] = without;
    state.counters["late_p99_us_two_pages"] = with;
    state.counters["ratio"] = without > 0 ? with / without : 0;
    state.counters["samples_each"] = double(std::min(quiet.size(), streaming.size()));
    state.counters["stream_kB_per_s_per_page"] =
        double(bytes) / 2 / 1000 / (kRounds * std::chrono::duration<double>(kBlock).count());
  }
}
BENCHMARK(BM_DriverLatenessWithTwoStreamingPages)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
