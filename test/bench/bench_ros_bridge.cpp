// The ROS bridge's setpoint round trip through myp-sim-node: a move_joint(block=false) per
// setpoint at the driver's 100 Hz, the time the call takes and the time until the robot's
// joint_states show the arm moving to it; and how many setpoints per second the bridge
// sustains back to back. Needs ROS_MASTER_URI (scripts/bench.sh starts a master).
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>

#include "star/ArmInterface.hpp"
#include "star/ArmKinematicsInterface.hpp"
#include "star/Config.hpp"
#include "star/Plugin.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct Rig {
  pid_t node = -1;
  star::RealtimeClock clock;
  star::PluginLoader loader{star::PluginLoader::searchPathFromEnvironment()};
  std::shared_ptr<star::ArmKinematicsInterface> kinematics;
  std::shared_ptr<star::ArmInterface> arm;
  std::string error;

  Rig() {
    const std::string ns = "/star_bench_" + std::to_string(getpid());
    const std::string log = "/tmp/star_bench_myp_sim.log";
    node = fork();
    if (node == 0) {
      freopen(log.c_str(), "w", stdout);
      const std::string nsArg = "_namespace:=" + ns;
      execl(STAR_BIN_DIR "/myp-sim-node", "myp-sim-node", nsArg.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    for (int i = 0; i < 500; ++i) {
      std::ifstream f(log);
      std::string t((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
      if (t.find("serving") != std::string::npos) break;
      std::this_thread::sleep_for(20ms);
    }
    auto k = loader.create<star::ArmKinematicsInterface>("arm_prob3_kinematics");
    auto a = loader.create<star::ArmInterface>("arm_prob3_ros");
    if (!k || !a) {
      error = "plugins not found: source env-star.sh";
      return;
    }
    kinematics = k.value();
    kinematics->configure({&clock, nullptr, "k"});
    arm = a.value();
    arm->properties().find("Namespace")->setFromText(ns);
    if (auto s = arm->configure({&clock, nullptr, "arm"}); !s) error = s.message();
    if (error.empty())
      if (auto r = arm->connect({kinematics->jointNames(), kinematics->limits()}); !r.ok())
        error = r.message;
  }
  ~Rig() {
    if (arm) arm->cleanupHook();
    if (node > 0) {
      kill(node, SIGINT);
      waitpid(node, nullptr, 0);
    }
  }
};

void report(benchmark::State& state, const char* name, std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  if (ms.empty()) return;
  state.counters[std::string(name) + "_median_ms"] = ms[ms.size() / 2];
  state.counters[std::string(name) + "_p99_ms"] = ms[ms.size() * 99 / 100];
}

void BM_BridgeSetpointRoundTrip100Hz(benchmark::State& state) {
  for (auto _ : state) {
    Rig rig;
    if (!rig.error.empty()) {
      state.SkipWithError(rig.error.c_str());
      return;
    }
    std::vector<double> callMs, reflectMs;
    std::vector<double> q = {0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0};
    const std::vector<double> zeros(6, 0.0);
    star::manipulation_msgs::JointState s;
    auto next = Clock::now();
    for (int i = 0; i < 300; ++i) {
      next += 10ms;
      rig.arm->readJointState(s);
      const double before = s.positions[0];
      q[0] = 0.05 * std::sin(i * 0.05);  // a gentle motion of joint 1
      const auto t0 = Clock::now();
      if (!rig.arm->sendJointSetpoint(q, zeros, zeros).ok()) break;
      const auto t1 = Clock::now();
      callMs.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      // joint_states reflecting it: the first state after the call in which joint 1 moved.
      while (Clock::now() < next) {
        rig.arm->readJointState(s);
        if (std::fabs(s.positions[0] - before) > 1e-9) {
          reflectMs.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
          break;
        }
        std::this_thread::sleep_for(100us);
      }
      std::this_thread::sleep_until(next);
    }
    report(state, "move_joint_call", callMs);
    report(state, "joint_states_reflect", reflectMs);
    state.counters["reflected"] = double(reflectMs.size());
    state.counters["sent"] = double(callMs.size());
  }
}
BENCHMARK(BM_BridgeSetpointRoundTrip100Hz)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_BridgeSetpointsPerSecond(benchmark::State& state) {
  for (auto _ : state) {
    Rig rig;
    if (!rig.error.empty()) {
      state.SkipWithError(rig.error.c_str());
      return;
    }
    std::vector<double> q = {0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0};
    const std::vector<double> zeros(6, 0.0);
    const int n = 2000;
    const auto t0 = Clock::now();
    int sent = 0;
    for (int i = 0; i < n; ++i) {
      q[0] = 0.01 * std::sin(i * 0.01);
      if (!rig.arm->sendJointSetpoint(q, zeros, zeros).ok()) break;
      ++sent;
    }
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    state.counters["setpoints_per_s"] = sent / s;
    state.counters["sent"] = sent;
  }
}
BENCHMARK(BM_BridgeSetpointsPerSecond)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
