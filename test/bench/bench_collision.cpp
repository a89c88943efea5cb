// Collision benchmarks, side by side with the KDL plugin's FK of the same configurations: one
// configuration against itself, the table and two boxes (colliding or not, and the clearance),
// and the 0.3 m line of bench_kinematics with and without checking the whole trajectory.
// Run: build/bin/bench_collision (see docs/performance.md).
#include <benchmark/benchmark.h>

#include <fstream>
#include <random>

#include "KinematicsFixture.hpp"
#include "star/CollisionInterface.hpp"

namespace {

using namespace startest;

const std::vector<double> kReady = {0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0};

star::ArmKinematicsInterface& kinematics(bool analytic = false) {
  static LoadedKinematics kdl = loadKinematics("arm_prob3_kinematics");
  static LoadedKinematics closedForm = loadKinematics("arm_prob3_analytic_kinematics");
  LoadedKinematics& loaded = analytic ? closedForm : kdl;
  if (!loaded.status.ok()) throw std::runtime_error(loaded.status.message());
  return *loaded.k;
}

// The shipped collision cfg with a scene of the table and two boxes beside the ready pose.
star::CollisionInterface& collision() {
  static star::RealtimeClock clock;
  static std::shared_ptr<star::CollisionInterface> c = [] {
    const std::string scene = "/tmp/bench_collision_scene.xml";
    std::ofstream(scene) << "<scene><halfspace name=\"table\" normal=\"0 0 1\"/>"
                            "<box name=\"left\" size=\"0.2 0.2 0.3\" xyz=\"-0.35 0.35 0.15\"/>"
                            "<box name=\"right\" size=\"0.2 0.2 0.3\" xyz=\"0.35 -0.45 0.15\"/>"
                            "</scene>";
    star::PluginLoader loader({STAR_BUILD_LIB_DIR});
    auto made = loader.create<star::CollisionInterface>("fcl_collision");
    if (!made) throw std::runtime_error(made.message());
    auto cfg = star::parseFunctionalityConfig(STAR_SOURCE_DIR "/cfg/plugins/fcl_collision.xml");
    if (!cfg) throw std::runtime_error(cfg.message());
    star::applyProperties(made.value()->properties(), cfg->properties, "fcl_collision");
    made.value()->properties().find("Scene")->setFromText(scene);
    if (star::Status s = made.value()->configure({&clock, nullptr, "fcl_collision"}); !s)
      throw std::runtime_error(s.message());
    return made.value();
  }();
  return *c;
}

std::vector<std::vector<double>> configurations(bool random) {
  if (!random) return {kReady};
  std::mt19937 rng(5);
  std::vector<std::vector<double>> out;
  for (int i = 0; i < 1024; ++i) out.push_back(vec(prob3ref::randomWithinLimits(rng)));
  return out;
}

void BM_FkKdlPlugin(benchmark::State& state) {
  auto& k = kinematics();
  const auto qs = configurations(state.range(0) != 0);
  star::Transform3D pose;
  size_t i = 0;
  for (auto _ : state) {
    k.computeDirectKinematics(qs[i++ % qs.size()], pose);
    benchmark::DoNotOptimize(pose);
  }
}
BENCHMARK(BM_FkKdlPlugin)->Arg(0)->Arg(1);

void checkBench(benchmark::State& state, star::CollisionQuery query) {
  auto& c = collision();
  const auto qs = configurations(state.range(0) != 0);
  size_t i = 0, colliding = 0, calls = 0;
  for (auto _ : state) {
    const star::CollisionResult r = c.checkConfiguration(qs[i++ % qs.size()], query);
    colliding += r.colliding();
    ++calls;
    benchmark::DoNotOptimize(r);
  }
  state.counters["colliding"] = double(colliding) / double(calls);
}
void BM_CheckCollision(benchmark::State& s) { checkBench(s, star::CollisionQuery::Collision); }
void BM_CheckClearance(benchmark::State& s) { checkBench(s, star::CollisionQuery::Clearance); }
BENCHMARK(BM_CheckCollision)->Arg(0)->Arg(1);
BENCHMARK(BM_CheckClearance)->Arg(0)->Arg(1);

void lineBench(benchmark::State& state, bool analytic, bool check) {
  auto& k = kinematics(analytic);
  auto& c = collision();
  star::Transform3D start;
  k.computeDirectKinematics(kReady, start);
  const auto goal = star::Transform3D::fromXYZRPY(0.245, 0.26, 0.214, M_PI, 0, M_PI);
  star::manipulation_msgs::JointTrajectory traj;
  for (auto _ : state) {
    const auto r = k.computeLinearTrajectory(start, goal, traj, kReady);
    if (!r.ok()) state.SkipWithError(r.message.c_str());
    if (check && !c.checkTrajectory(traj).clear()) state.SkipWithError("the line collides");
  }
  state.counters["points"] = double(traj.points.size());
}
void BM_Line03mKdl(benchmark::State& s) { lineBench(s, false, false); }
void BM_Line03mKdlChecked(benchmark::State& s) { lineBench(s, false, true); }
void BM_Line03mAnalytic(benchmark::State& s) { lineBench(s, true, false); }
void BM_Line03mAnalyticChecked(benchmark::State& s) { lineBench(s, true, true); }
BENCHMARK(BM_Line03mKdl)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Line03mKdlChecked)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Line03mAnalytic)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Line03mAnalyticChecked)->Unit(benchmark::kMillisecond);

void BM_TrajectoryCheckOnly(benchmark::State& state) {
  auto& k = kinematics();
  auto& c = collision();
  star::Transform3D start;
  k.computeDirectKinematics(kReady, start);
  const auto goal = star::Transform3D::fromXYZRPY(0.245, 0.26, 0.214, M_PI, 0, M_PI);
  star::manipulation_msgs::JointTrajectory traj;
  k.computeLinearTrajectory(start, goal, traj, kReady);
  for (auto _ : state) benchmark::DoNotOptimize(c.checkTrajectory(traj).clear());
  state.counters["points"] = double(traj.points.size());
}
BENCHMARK(BM_TrajectoryCheckOnly)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
