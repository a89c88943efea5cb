// Timing a six-joint JOINT motion: the time to compute the phase-synchronised profile of the
// joint-space segment (each joint's limits over its distance, the tightest of them, the profile),
// jerk-limited beside the trapezoid in the same run; and sampling it, as a planner does at every
// point; and planning a controlled stop (PathBrake) in the driver's period, on a JOINT motion's
// segment and on a curved path, against that period (10 ms).
// Run: build/bin/bench_trajectory (docs/performance.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "star/trajectory/JerkLimitedProfile.hpp"
#include "star/trajectory/PathBrake.hpp"
#include "star/trajectory/Sampling.hpp"
#include "star/trajectory/SegmentLimits.hpp"
#include "star/trajectory/TrapezoidProfile.hpp"

namespace {

using star::trajectory::AxisLimits;
using star::trajectory::JerkLimitedProfile;
using star::trajectory::TrapezoidProfile;

// The P-Rob 3's joint limits (rad/s, rad/s^2, rad/s^3), LimitMargin 0.8 applied.
constexpr std::array<double, 6> kVelocity = {1.396, 1.396, 1.955, 2.234, 2.234, 2.234};
constexpr std::array<double, 6> kAcceleration = {2.094, 2.094, 3.491, 2.793, 2.793, 5.585};
constexpr std::array<double, 6> kJerk = {20.94, 20.94, 34.91, 27.93, 27.93, 55.85};

// 1024 random moves of the six joints (up to 2 rad each), so that no branch is always taken.
const std::vector<std::vector<double>>& moves() {
  static const std::vector<std::vector<double>> all = [] {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-2, 2);
    std::vector<std::vector<double>> out(1024, std::vector<double>(6));
    for (auto& m : out)
      for (double& d : m) d = u(rng);
    return out;
  }();
  return all;
}

star::JointLimits fullLimits() {
  star::JointLimits l;
  for (size_t j = 0; j < 6; ++j) {  // the arm's own: kVelocity... are 0.8 of them
    l.maxVelocity.push_back(kVelocity[j] / 0.8);
    l.maxAcceleration.push_back(kAcceleration[j] / 0.8);
    l.maxJerk.push_back(kJerk[j] / 0.8);
  }
  return l;
}

// The segment parameter's limits (the library's, as a JOINT motion computes them), with
// LimitMargin 0.8, from rest at zero to the move.
AxisLimits segmentLimits(const std::vector<double>& to) {
  static const star::JointLimits limits = fullLimits();
  static const std::vector<double> zero(6, 0.0);
  return star::trajectory::segmentLimits(zero, to, limits, 0.8);
}

void BM_JointMotionTrapezoid(benchmark::State& state) {
  size_t i = 0;
  for (auto _ : state) {
    const AxisLimits s = segmentLimits(moves()[i++ & 1023]);
    const TrapezoidProfile p(1.0, s.velocity, s.acceleration);
    benchmark::DoNotOptimize(p.duration());
  }
}
BENCHMARK(BM_JointMotionTrapezoid);

void BM_JointMotionJerkLimited(benchmark::State& state) {
  size_t i = 0;
  JerkLimitedProfile p;
  for (auto _ : state) {
    const AxisLimits s = segmentLimits(moves()[i++ & 1023]);
    if (!JerkLimitedProfile::restToRest(1.0, s, p).ok()) state.SkipWithError("refused");
    benchmark::DoNotOptimize(p.duration());
  }
}
BENCHMARK(BM_JointMotionJerkLimited);

// One sample of the profile (position, velocity, acceleration, jerk) at a random time.
void BM_JerkLimitedSample(benchmark::State& state) {
  JerkLimitedProfile p;
  JerkLimitedProfile::restToRest(1.0, segmentLimits(moves()[0]), p);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0, p.duration());
  std::vector<double> times(1024);
  for (double& t : times) t = u(rng);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(p.at(times[i++ & 1023]));
}
BENCHMARK(BM_JerkLimitedSample);

// A trajectory as the driver gets one: points every 10 ms with their velocities, joint j at
// `position(j, angle)` as the angle runs along a jerk-limited profile of 2 rad.
template <typename Position, typename Rate>
star::manipulation_msgs::JointTrajectory alongAnAngle(Position position, Rate rate) {
  JerkLimitedProfile angle;
  JerkLimitedProfile::restToRest(2.0, {1.0, 1.5, 15.0}, angle);
  star::manipulation_msgs::JointTrajectory t;
  for (double time = 0;; time += 0.01) {
    const double at = std::min(time, angle.duration());
    const auto a = angle.at(at);
    star::manipulation_msgs::JointTrajectoryPoint p;
    for (size_t j = 0; j < 6; ++j) {
      p.positions.push_back(position(j, a.position));
      p.velocities.push_back(rate(j, a.position) * a.velocity);
    }
    p.time_from_start = at;
    t.points.push_back(p);
    if (at >= angle.duration()) break;
  }
  return t;
}

// Planning the brake from 1 s into the motion (at cruise), as the driver does when a stop comes.
void planBrakes(benchmark::State& state, const star::manipulation_msgs::JointTrajectory& t) {
  const star::JointLimits l = fullLimits();
  star::trajectory::PathBrake brake;
  brake.reserve(6);
  std::vector<double> q, qd, qdd;  // where the last setpoint was
  star::trajectory::TrajectorySampler().sample(t, 1.0, q, qd, qdd);
  for (auto _ : state) {
    if (!brake.plan(t, 1.0, qdd, l, 0.999, 0.01).ok()) state.SkipWithError("no brake");
    benchmark::DoNotOptimize(brake.duration());
  }
  state.counters["brake_s"] = brake.duration();
}

void BM_PathBrakeOnASegment(benchmark::State& state) {
  planBrakes(state, alongAnAngle([](size_t j, double a) { return 0.1 * double(j + 1) * a; },
                                 [](size_t j, double) { return 0.1 * double(j + 1); }));
}
BENCHMARK(BM_PathBrakeOnASegment);

void BM_PathBrakeOnACurve(benchmark::State& state) {
  planBrakes(state,
             alongAnAngle([](size_t j, double a) { return 0.5 * std::cos(a + double(j)); },
                          [](size_t j, double a) { return -0.5 * std::sin(a + double(j)); }));
}
BENCHMARK(BM_PathBrakeOnACurve);

}  // namespace

BENCHMARK_MAIN();
