// The jog controller's step against its own parts, on the KDL plugin and the shipped collision
// cfg (the table): a twist jog down towards the table and back (three Jacobians with their SVD,
// three clearance queries a step at most), a joint jog, and as the baselines one clearance query
// and one Jacobian at the same configuration. Run: build/bin/bench_jogging (docs/performance.md).
#include <benchmark/benchmark.h>

#include "CollisionFixture.hpp"
#include "KinematicsFixture.hpp"
#include "star/jogging/JogController.hpp"

namespace {

using star::manipulation_msgs::JogCommand;

const std::vector<double> kAboveTable = {0, 0.3, 1.2, 0, 1.6415927, 0};

struct Arm {
  startest::LoadedKinematics kin = startest::loadKinematics(startest::kKdlPlugin);
  startest::LoadedCollision col = startest::loadCollision();
};
Arm& arm() {
  static Arm a;
  if (!a.kin.status.ok() || !a.col.status.ok()) throw std::runtime_error("plugins did not load");
  return a;
}

// Down for 1.5 s (into the slowing band above the table, to rest), up for 1.5 s, again.
void BM_JogStep(benchmark::State& state) {
  Arm& a = arm();
  star::jogging::JogController jog;
  if (!jog.configure({}, a.kin.k->limits(), *a.kin.k, a.col.c.get()).ok() ||
      !jog.start(kAboveTable).ok())
    throw std::runtime_error("jog did not start");
  JogCommand down, up, joint;
  down.frame = up.frame = JogCommand::Frame::Base;
  down.twist = {0, 0, -1, 0, 0, 0};
  up.twist = {0, 0, 1, 0, 0, 0};
  joint.velocities = {0.3, 0, 0, 0, 0, 0};
  const bool twist = state.range(0) != 0;
  int k = 0, slowed = 0;
  for (auto _ : state) {
    const JogCommand* c = !twist ? (k % 300 < 150 ? &joint : nullptr) : k % 300 < 150 ? &down : &up;
    const star::jogging::JogStep s = jog.step(c, 0);
    slowed += s.state == star::jogging::JogState::Slowed;
    ++k;
    benchmark::DoNotOptimize(s);
  }
  state.counters["slowed"] = double(slowed) / double(k);
}
BENCHMARK(BM_JogStep)->Arg(1)->Arg(0);

void BM_ClearanceQuery(benchmark::State& state) {
  Arm& a = arm();
  for (auto _ : state)
    benchmark::DoNotOptimize(
        a.col.c->checkConfiguration(kAboveTable, star::CollisionQuery::Clearance));
}
BENCHMARK(BM_ClearanceQuery);

void BM_Jacobian(benchmark::State& state) {
  Arm& a = arm();
  star::ToolJacobian j;
  for (auto _ : state) benchmark::DoNotOptimize(a.kin.k->computeJacobian(kAboveTable, j));
}
BENCHMARK(BM_Jacobian);

}  // namespace

BENCHMARK_MAIN();
