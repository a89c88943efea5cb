// Kinematics benchmarks: the KDL plugin's FK against raw KDL JntToCart on the same chain, IK
// cold (zero seed) and warm (seed near the answer), and a 0.3 m line at 1 mm steps.
// Run: build/bin/bench_kinematics (see docs/performance.md).
#include <benchmark/benchmark.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <random>

#include "KinematicsFixture.hpp"

namespace {

using namespace startest;

star::ArmKinematicsInterface& plugin() {
  static LoadedKinematics loaded = loadKinematics("arm_prob3_kinematics");
  if (!loaded.status.ok()) throw std::runtime_error(loaded.status.reason());
  return *loaded.k;
}

std::vector<prob3ref::Q> randomConfigurations(size_t n) {
  std::mt19937 rng(5);
  std::vector<prob3ref::Q> out;
  for (size_t i = 0; i < n; ++i) out.push_back(prob3ref::randomWithinLimits(rng));
  return out;
}

void BM_FkPlugin(benchmark::State& state) {
  auto& k = plugin();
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
BENCHMARK(BM_FkPlugin);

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

void ikBench(benchmark::State& state, bool warm) {
  auto& k = plugin();
  const auto qs = randomConfigurations(512);
  std::mt19937 rng(6);
  std::vector<star::Transform3D> poses;
  std::vector<std::vector<double>> seeds;
  for (const auto& q : qs) {
    poses.push_back(toTransform(prob3ref::fk(q)));
    std::vector<double> s = vec(q);
    for (size_t j = 0; j < 6; ++j)
      s[j] = std::clamp(s[j] + std::uniform_real_distribution<double>(-0.05, 0.05)(rng),
                        prob3ref::kLower[j], prob3ref::kUpper[j]);
    seeds.push_back(s);
  }
  std::vector<double> out;
  size_t i = 0, ok = 0, calls = 0;
  for (auto _ : state) {
    const size_t n = i++ % poses.size();
    const auto r = warm ? k.computeInverseKinematics(poses[n], out, seeds[n])
                        : k.computeInverseKinematics(poses[n], out);
    ok += r.ok();
    ++calls;
  }
  state.counters["success_rate"] = double(ok) / double(calls);
}
void BM_IkWarm(benchmark::State& s) { ikBench(s, true); }
void BM_IkCold(benchmark::State& s) { ikBench(s, false); }
BENCHMARK(BM_IkWarm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkCold)->Unit(benchmark::kMicrosecond)->Iterations(512);

void BM_Line03m(benchmark::State& state) {
  auto& k = plugin();
  const std::vector<double> ready = {0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0};
  star::Transform3D start;
  k.computeDirectKinematics(ready, start);
  const auto goal = star::Transform3D::fromXYZRPY(0.245, 0.26, 0.214, M_PI, 0, M_PI);
  star::manipulation_msgs::JointTrajectory traj;
  size_t points = 0;
  for (auto _ : state) {
    const auto r = k.computeLinearTrajectory(start, goal, traj, ready);
    if (!r.ok()) state.SkipWithError(r.message.c_str());
    points = traj.points.size();
  }
  state.counters["line_m"] = star::positionDistance(start, goal);
  state.counters["points"] = double(points);
}
BENCHMARK(BM_Line03m)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
