// Kinematics benchmarks: the plugins' FK against raw KDL JntToCart on the same chain, IK cold
// (zero seed), warm (seed near the answer) and all branches, and a 0.3 m line at 1 mm steps
// beside the IK calls it needs. Ratios between rows of one run are what docs/performance.md
// reports.
// Run: build/bin/bench_kinematics (see docs/performance.md).
#include <benchmark/benchmark.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <algorithm>
#include <ctime>
#include <map>
#include <random>

#include "KinematicsFixture.hpp"

namespace {

using namespace startest;

star::ArmKinematicsInterface& plugin(bool analytic = false) {
  static LoadedKinematics kdl = loadKinematics("arm_prob3_kinematics");
  static LoadedKinematics closedForm = loadKinematics("arm_prob3_analytic_kinematics");
  LoadedKinematics& loaded = analytic ? closedForm : kdl;
  if (!loaded.status.ok()) throw std::runtime_error(loaded.status.message());
  return *loaded.k;
}

std::vector<prob3ref::Q> randomConfigurations(size_t n) {
  std::mt19937 rng(5);
  std::vector<prob3ref::Q> out;
  for (size_t i = 0; i < n; ++i) out.push_back(prob3ref::randomWithinLimits(rng));
  return out;
}

void fkBench(benchmark::State& state, bool analytic) {
  auto& k = plugin(analytic);
  const auto qs = randomConfigurations(1024);
  std::vector<std::vector<double>> vs;
  for (const auto& q : qs) vs.push_back(vec(q));
  star::Transform3D pose;
  size_t i = 0;
  for (auto _ : state) {
    k.computeDirectKinematics(vs[i++ & 1023], pose);
    benchmark::DoNotOptimize(pose);
  }
}
void BM_FkPlugin(benchmark::State& s) { fkBench(s, false); }
void BM_FkAnalytic(benchmark::State& s) { fkBench(s, true); }
BENCHMARK(BM_FkPlugin);
BENCHMARK(BM_FkAnalytic);

void BM_FkRawKdl(benchmark::State& state) {
  KDL::Tree tree;
  kdl_parser::treeFromFile(STAR_SOURCE_DIR "/urdf/prob3.urdf", tree);
  KDL::Chain chain;
  tree.getChain("base_link", "tcp_link", chain);
  KDL::ChainFkSolverPos_recursive fk(chain);
  const auto qs = randomConfigurations(1024);
  std::vector<KDL::JntArray> js;
  for (const auto& q : qs) {
    KDL::JntArray j(6);
    for (unsigned k = 0; k < 6; ++k) j(k) = q[k];
    js.push_back(j);
  }
  KDL::Frame f;
  size_t i = 0;
  for (auto _ : state) {
    fk.JntToCart(js[i++ & 1023], f);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_FkRawKdl);

enum class Ik { Warm, Cold, AllBranches };

// The same 512 poses (random in-limit configurations) for every plugin and mode.
void ikBench(benchmark::State& state, bool analytic, Ik mode) {
  auto& k = plugin(analytic);
  const auto qs = randomConfigurations(512);
  std::mt19937 rng(6);
  std::vector<star::Transform3D> poses;
  std::vector<std::vector<double>> seeds;
  for (const auto& q : qs) {
    poses.push_back(star::fromEigen(prob3ref::fk(q)));
    std::vector<double> s = vec(q);
    for (size_t j = 0; j < 6; ++j)
      s[j] = std::clamp(s[j] + std::uniform_real_distribution<double>(-0.05, 0.05)(rng),
                        prob3ref::kLower[j], prob3ref::kUpper[j]);
    seeds.push_back(s);
  }
  std::vector<double> out;
  star::JointSolutions all;  // the caller's buffer, reused
  size_t i = 0, ok = 0, calls = 0;
  for (auto _ : state) {
    const size_t n = i++ % poses.size();
    const auto r = mode == Ik::Warm   ? k.computeInverseKinematics(poses[n], out, seeds[n])
                   : mode == Ik::Cold ? k.computeInverseKinematics(poses[n], out)
                                      : k.computeInverseKinematicsAll(poses[n], all);
    ok += r.ok();
    ++calls;
  }
  state.counters["success_rate"] = double(ok) / double(calls);
}
void BM_IkKdlWarm(benchmark::State& s) { ikBench(s, false, Ik::Warm); }
void BM_IkKdlCold(benchmark::State& s) { ikBench(s, false, Ik::Cold); }
void BM_IkAnalyticWarm(benchmark::State& s) { ikBench(s, true, Ik::Warm); }
void BM_IkAnalyticCold(benchmark::State& s) { ikBench(s, true, Ik::Cold); }
void BM_IkAnalyticAllBranches(benchmark::State& s) { ikBench(s, true, Ik::AllBranches); }
BENCHMARK(BM_IkKdlWarm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkKdlCold)->Unit(benchmark::kMicrosecond)->Iterations(512);
BENCHMARK(BM_IkAnalyticWarm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkAnalyticCold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkAnalyticAllBranches)->Unit(benchmark::kMicrosecond);

// The line of every line row: from the ready pose to (0.245, 0.26, 0.214, pi, 0, pi).
struct BenchLine {
  std::vector<double> ready = {0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0};
  star::Transform3D start;
  star::Transform3D goal = star::Transform3D::fromXYZRPY(0.245, 0.26, 0.214, M_PI, 0, M_PI);
};

BenchLine benchLine(star::ArmKinematicsInterface& k) {
  BenchLine l;
  k.computeDirectKinematics(l.ready, l.start);
  return l;
}

void lineBench(benchmark::State& state, bool analytic) {
  auto& k = plugin(analytic);
  const BenchLine l = benchLine(k);
  star::manipulation_msgs::JointTrajectory traj;
  size_t points = 0;
  double timeScale = 0;
  for (auto _ : state) {
    const auto r = k.computeLinearTrajectory(l.start, l.goal, traj, l.ready);
    if (!r.ok()) state.SkipWithError(r.message.c_str());
    points = traj.points.size();
    timeScale = r.report.timeScale;
  }
  state.counters["duration_s"] = traj.duration();
  state.counters["line_m"] = star::positionDistance(l.start, l.goal);
  state.counters["points"] = double(points);
  state.counters["time_scale"] = timeScale;  // below 1: a joint limit slowed the line
}
void BM_Line03mKdl(benchmark::State& s) { lineBench(s, false); }
void BM_Line03mAnalytic(benchmark::State& s) { lineBench(s, true); }
BENCHMARK(BM_Line03mKdl)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Line03mAnalytic)->Unit(benchmark::kMillisecond);

// The same line timed by the trapezoid (MaxToolJerk 0), beside the jerk-limited rows above: what
// the S-curve costs the planner (the planner's time, not the motion's: duration_s says that).
void trapezoidLineBench(benchmark::State& state, const char* pluginName) {
  static std::map<std::string, LoadedKinematics> loaded;
  LoadedKinematics& l = loaded[pluginName];
  if (!l.k) l = loadKinematics(pluginName, {{"MaxToolJerk", "0"}});
  if (!l.status.ok()) throw std::runtime_error(l.status.message());
  const BenchLine line = benchLine(*l.k);
  star::manipulation_msgs::JointTrajectory traj;
  for (auto _ : state) {
    const auto r = l.k->computeLinearTrajectory(line.start, line.goal, traj, line.ready);
    if (!r.ok()) state.SkipWithError(r.message.c_str());
  }
  state.counters["duration_s"] = traj.duration();
}
void BM_Line03mKdlTrapezoid(benchmark::State& s) { trapezoidLineBench(s, "arm_prob3_kinematics"); }
void BM_Line03mAnalyticTrapezoid(benchmark::State& s) {
  trapezoidLineBench(s, "arm_prob3_analytic_kinematics");
}
BENCHMARK(BM_Line03mKdlTrapezoid)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Line03mAnalyticTrapezoid)->Unit(benchmark::kMillisecond);

// The IK calls the line needs, alone: the poses of its planned points, solved in turn. The
// closed form: all branches at every point; KDL: NR_JL seeded with the previous point (warm).
class LineIkCalls {
 public:
  LineIkCalls(star::ArmKinematicsInterface& k, const BenchLine& l, bool analytic)
      : k_(k), analytic_(analytic) {
    planned = k.computeLinearTrajectory(l.start, l.goal, traj_, l.ready);
    poses_.resize(traj_.points.size());
    for (size_t i = 0; i < poses_.size(); ++i)
      k.computeDirectKinematics(traj_.points[i].positions, poses_[i]);
  }
  void run() {
    for (size_t i = 0; i < poses_.size(); ++i) {
      const auto r = analytic_ ? k_.computeInverseKinematicsAll(poses_[i], all_)
                               : k_.computeInverseKinematics(
                                     poses_[i], q_, traj_.points[i == 0 ? 0 : i - 1].positions);
      failed += !r.ok();
    }
  }
  size_t calls() const { return poses_.size(); }
  star::LinearTrajectoryResult planned;
  size_t failed = 0;

 private:
  star::ArmKinematicsInterface& k_;
  bool analytic_;
  star::manipulation_msgs::JointTrajectory traj_;
  std::vector<star::Transform3D> poses_;
  star::JointSolutions all_;
  std::vector<double> q_;
};

void lineIkCallsBench(benchmark::State& state, bool analytic) {
  auto& k = plugin(analytic);
  LineIkCalls calls(k, benchLine(k), analytic);
  if (!calls.planned.ok()) {
    state.SkipWithError(calls.planned.message.c_str());
    return;
  }
  for (auto _ : state) calls.run();
  state.counters["calls"] = double(calls.calls());
  state.counters["failed"] = double(calls.failed);
}
void BM_Line03mIkCallsKdl(benchmark::State& s) { lineIkCallsBench(s, false); }
void BM_Line03mIkCallsAnalytic(benchmark::State& s) { lineIkCallsBench(s, true); }
BENCHMARK(BM_Line03mIkCallsKdl)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Line03mIkCallsAnalytic)->Unit(benchmark::kMillisecond);

// The line and its IK calls in alternation, each timed on its own (thread CPU time, so that a
// preemption by another process is not counted): the load of a shared machine falls on both
// alike, and the ratio of their medians is the line's goal (at most 1.5).
double threadCpuUs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e6 + double(ts.tv_nsec) * 1e-3;
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}
void lineOverIkCallsBench(benchmark::State& state, bool analytic) {
  auto& k = plugin(analytic);
  const BenchLine l = benchLine(k);
  LineIkCalls calls(k, l, analytic);
  star::manipulation_msgs::JointTrajectory traj;
  std::vector<double> lineUs, callsUs;
  for (auto _ : state) {
    const double t0 = threadCpuUs();
    const auto r = k.computeLinearTrajectory(l.start, l.goal, traj, l.ready);
    const double t1 = threadCpuUs();
    calls.run();
    const double t2 = threadCpuUs();
    if (!r.ok()) state.SkipWithError(r.message.c_str());
    lineUs.push_back(t1 - t0);
    callsUs.push_back(t2 - t1);
  }
  state.counters["line_us"] = median(lineUs);
  state.counters["ik_calls_us"] = median(callsUs);
  state.counters["line_over_ik_calls"] = median(lineUs) / median(callsUs);
  state.counters["failed"] = double(calls.failed);
}
void BM_Line03mOverIkCallsKdl(benchmark::State& s) { lineOverIkCallsBench(s, false); }
void BM_Line03mOverIkCallsAnalytic(benchmark::State& s) { lineOverIkCallsBench(s, true); }
BENCHMARK(BM_Line03mOverIkCallsKdl)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Line03mOverIkCallsAnalytic)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
