// Planning JOINT motions around obstacles (planning::JointPath with the ompl_planning plugin) on
// the fixed scene set of test/bench/planning_scenes (22 solvable problems, 2 goals enclosed in a
// cup; make_scenes.py wrote them), side by side with the straight segment's check of the same
// problems in the same run (the cost of a JOINT motion that needs no search); and the timing of
// the planned paths, blended through their waypoints, beside stopping at each (its baseline).
// Run: build/bin/bench_planning (see docs/performance.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "star/ArmKinematicsInterface.hpp"
#include "star/CollisionInterface.hpp"
#include "star/Config.hpp"
#include "star/MotionPlanningInterface.hpp"
#include "star/PluginSetup.hpp"
#include "star/planning/CollisionCheck.hpp"
#include "star/planning/JointPath.hpp"

namespace {

struct Problem {
  std::string scene;
  std::vector<double> start, goal;
  bool solvable = true;
  std::shared_ptr<star::CollisionInterface> c;
};

template <class I>
std::shared_ptr<I> make(const std::string& plugin,
                        const std::map<std::string, std::string>& overrides = {}) {
  static star::RealtimeClock clock;
  star::PluginLoader loader({STAR_BUILD_LIB_DIR});
  star::PluginSettings settings{STAR_SOURCE_DIR "/cfg/plugins/" + plugin + ".xml", {}};
  for (const auto& [key, value] : overrides)
    settings.properties.push_back({key, value, star::Source{"bench", 0}});
  auto made = star::startPlugin<I>(loader, plugin, settings, {&clock, nullptr, plugin});
  if (!made) throw std::runtime_error(made.message());
  return made.value();
}

std::vector<Problem>& problems() {
  static std::vector<Problem> all = [] {
    const std::string dir = STAR_SOURCE_DIR "/test/bench/planning_scenes/";
    std::ifstream f(dir + "problems.txt");
    std::vector<Problem> out;
    for (std::string line; std::getline(f, line);) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream is(line);
      Problem p;
      p.start.resize(6);
      p.goal.resize(6);
      is >> p.scene;
      for (double& v : p.start) is >> v;
      for (double& v : p.goal) is >> v;
      is >> p.solvable;
      p.c = make<star::CollisionInterface>("fcl_collision", {{"Scene", dir + p.scene}});
      out.push_back(std::move(p));
    }
    if (out.size() < 20) throw std::runtime_error("fewer than 20 scenes in " + dir);
    return out;
  }();
  return all;
}

star::ArmKinematicsInterface& kinematics() {
  static auto k = make<star::ArmKinematicsInterface>("arm_prob3_kinematics");
  return *k;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())))];
}

// The baseline: the straight segment's continuous check, every problem once per iteration.
void BM_StraightSegmentCheck(benchmark::State& state) {
  auto& all = problems();
  for (auto _ : state)
    for (Problem& p : all)
      if (p.solvable) benchmark::DoNotOptimize(p.c->checkMotion(p.start, p.goal));
}
BENCHMARK(BM_StraightSegmentCheck)->Unit(benchmark::kMillisecond);

// Every solvable problem once per iteration, RandomSeed 1, 2, ... from one iteration to the next;
// the counters are over every plan of the run.
void BM_PlanAroundObstacles(benchmark::State& state) {
  auto& all = problems();
  auto planner = make<star::MotionPlanningInterface>("ompl_planning");
  std::vector<double> times;
  double checkSeconds = 0, planSeconds = 0;
  size_t plans = 0, solved = 0, seed = 0;
  for (auto _ : state) {
    planner->properties().find("RandomSeed")->setFromText(std::to_string(++seed));
    for (Problem& p : all) {
      if (!p.solvable) continue;
      star::planning::JointPath path;
      const auto t0 = std::chrono::steady_clock::now();
      const star::MotionPlanningResult r = star::planning::planJointPath(
          *p.c, *planner, kinematics().limits(), p.start, p.goal, path);
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      ++plans;
      solved += r.ok() ? 1 : 0;
      checkSeconds += r.report.collisionTime_s;
      planSeconds += r.report.planningTime_s;
    }
  }
  state.counters["median_ms"] = 1000 * percentile(times, 0.5);
  state.counters["p95_ms"] = 1000 * percentile(times, 0.95);
  state.counters["max_ms"] = 1000 * percentile(times, 1.0);
  state.counters["success_pct"] = 100.0 * static_cast<double>(solved) / static_cast<double>(plans);
  state.counters["collision_share_pct"] = 100 * checkSeconds / planSeconds;
  state.counters["plans"] = static_cast<double>(plans);
}
BENCHMARK(BM_PlanAroundObstacles)->Unit(benchmark::kMillisecond)->MinTime(5.0);

// The enclosed goals: each must fail, named, after the search's PlanningTime (1 s).
void BM_EnclosedGoalFails(benchmark::State& state) {
  auto& all = problems();
  auto planner = make<star::MotionPlanningInterface>("ompl_planning");
  size_t plans = 0, named = 0;
  double longest = 0;
  for (auto _ : state)
    for (Problem& p : all) {
      if (p.solvable) continue;
      star::planning::JointPath path;
      const star::MotionPlanningResult r = star::planning::planJointPath(
          *p.c, *planner, kinematics().limits(), p.start, p.goal, path);
      ++plans;
      named += r.code == star::MotionPlanningStatus::GoalEnclosed ? 1 : 0;
      longest = std::max(longest, r.report.planningTime_s);
    }
  state.counters["goal_enclosed_pct"] =
      100.0 * static_cast<double>(named) / static_cast<double>(plans);
  state.counters["longest_s"] = longest;
}
BENCHMARK(BM_EnclosedGoalFails)->Unit(benchmark::kMillisecond)->Iterations(2);

// The solvable problems' paths (RandomSeed 1), planned once for the timing rows.
struct PlannedPath {
  Problem* problem;
  std::vector<std::vector<double>> waypoints;
};

std::vector<PlannedPath>& plannedPaths() {
  static std::vector<PlannedPath> all = [] {
    auto planner = make<star::MotionPlanningInterface>("ompl_planning");
    std::vector<PlannedPath> out;
    for (Problem& p : problems()) {
      if (!p.solvable) continue;
      star::planning::JointPath path;
      if (star::planning::planJointPath(*p.c, *planner, kinematics().limits(), p.start, p.goal,
                                        path)
              .ok())
        out.push_back({&p, path.waypoints});
    }
    return out;
  }();
  return all;
}

// The baseline of the timing step: each planned path stopping at every waypoint, checked whole
// as the driver checks a received trajectory (what planJointMotionAround did before blends).
void BM_TimeStoppingAtEachWaypoint(benchmark::State& state) {
  auto& paths = plannedPaths();
  star::ArmKinematicsInterface& k = kinematics();
  for (auto _ : state)
    for (PlannedPath& p : paths) {
      star::manipulation_msgs::JointTrajectory t =
          star::planning::timeJointPath(p.waypoints, k.limits(), k.limitMargin(), 0.01);
      t.joint_names = k.jointNames();
      benchmark::DoNotOptimize(star::planning::collisionRefusal(k, *p.problem->c, t));
    }
  state.counters["paths"] = static_cast<double>(paths.size());
}
BENCHMARK(BM_TimeStoppingAtEachWaypoint)->Unit(benchmark::kMillisecond);

// The timing step as planJointMotionAround runs it: blended through the inner waypoints, checked,
// a colliding blend a stop. The counters: the blended durations over the stopping ones (median,
// worst, best, and the total's), and how many inner waypoints it still stops at.
void BM_TimeBlendedThroughWaypoints(benchmark::State& state) {
  auto& paths = plannedPaths();
  star::ArmKinematicsInterface& k = kinematics();
  std::vector<double> ratios;
  double blended = 0, stopping = 0;
  size_t inner = 0, stops = 0, colliding = 0;
  for (auto _ : state) {
    ratios.clear();
    blended = stopping = 0;
    inner = stops = colliding = 0;
    for (PlannedPath& p : paths) {
      star::manipulation_msgs::JointTrajectory t;
      star::planning::BlendReport report;
      if (!star::planning::timeJointPathAround(k, *p.problem->c, p.waypoints, 0.01, t, report))
        state.SkipWithError("a planned path's timing was refused");
      ratios.push_back(report.duration_s / report.stoppingDuration_s);
      blended += report.duration_s;
      stopping += report.stoppingDuration_s;
      inner += p.waypoints.size() - 2;
      stops += report.stops.size();
      colliding += report.collidingBlends;
    }
  }
  state.counters["ratio_median"] = percentile(ratios, 0.5);
  state.counters["ratio_max"] = percentile(ratios, 1.0);
  state.counters["ratio_min"] = percentile(ratios, 0.0);
  state.counters["ratio_total"] = blended / stopping;
  state.counters["inner_waypoints"] = static_cast<double>(inner);
  state.counters["stops"] = static_cast<double>(stops);
  state.counters["colliding_blends"] = static_cast<double>(colliding);
}
BENCHMARK(BM_TimeBlendedThroughWaypoints)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
