// PathBrake: a stop along a running trajectory's own path. Against random JOINT motions of the
// P-Rob 3's limits stopped at random times: every sample of the brake (one a period, as the
// driver sends them) within the velocity, acceleration and jerk limits, on the motion's joint
// segment, going forward only, at rest at the end; no faster than the fastest stop on the
// segment, and not much slower.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "star/planning/JointMotion.hpp"
#include "star/trajectory/JerkLimitedProfile.hpp"
#include "star/trajectory/PathBrake.hpp"
#include "star/trajectory/Sampling.hpp"

namespace {

using star::manipulation_msgs::JointTrajectory;
using star::trajectory::BrakeStatus;
using star::trajectory::PathBrake;

constexpr double kPeriod = 0.01, kScale = 0.999;

star::JointLimits prob3() {
  star::JointLimits l;
  l.lower = {-2.95903, -1.91148, -1.99927, -2.95153, -1.9977, -2.95833};
  l.upper = {2.95903, 1.91148, 1.99927, 2.95153, 1.9977, 2.95833};
  l.maxVelocity = {1.74533, 1.74533, 2.44346, 2.79253, 2.79253, 2.79253};
  l.maxAcceleration = {2.61799, 2.61799, 4.36332, 3.49066, 3.49066, 6.98132};
  l.maxJerk = {26.1799, 26.1799, 43.6332, 34.9066, 34.9066, 69.8132};
  return l;
}

struct Sample {
  std::vector<double> q, qd, qdd;
};

// The motion up to `from` as the driver samples it (every period), then the brake; the worst
// ratio of each derivative to its limit over the brake, and the brake's samples.
struct Braked {
  std::vector<Sample> samples;
  double worstV = 0, worstA = 0, worstJ = 0;
};

Braked brakeAt(const JointTrajectory& t, double from, const star::JointLimits& l,
               PathBrake& brake) {
  star::trajectory::TrajectorySampler sampler;
  Sample last{{}, {}, {}};
  sampler.sample(t, from, last.q, last.qd, last.qdd);
  const auto r = brake.plan(t, from, last.qdd, l, kScale, kPeriod);
  EXPECT_TRUE(r.ok()) << r.message;
  Braked out;
  Sample previous = last;
  for (double at = kPeriod;; at += kPeriod) {
    Sample s;
    brake.sample(t, std::min(at, brake.duration()), s.q, s.qd, s.qdd);
    for (size_t j = 0; j < s.q.size(); ++j) {
      out.worstV = std::max(out.worstV, std::fabs(s.qd[j]) / l.maxVelocity[j]);
      out.worstA = std::max(out.worstA, std::fabs(s.qdd[j]) / l.maxAcceleration[j]);
      // And the acceleration the velocities imply: a brake at rest within one sample would stop
      // the arm in no time with no acceleration on record.
      out.worstA = std::max(
          out.worstA, std::fabs(s.qd[j] - previous.qd[j]) / kPeriod / l.maxAcceleration[j] / 1.001);
      out.worstJ =
          std::max(out.worstJ, std::fabs(s.qdd[j] - previous.qdd[j]) / kPeriod / l.maxJerk[j]);
    }
    out.samples.push_back(s);
    previous = s;
    if (at >= brake.duration()) break;
  }
  return out;
}

TEST(PathBrake, RandomJointMotionsStoppedAnywhereBrakeWithinTheLimitsOnTheirSegment) {
  const star::JointLimits l = prob3();
  std::mt19937 rng(26);
  PathBrake brake;
  brake.reserve(6);
  double worstRatio = 0, slowest = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<double> q0(6), q1(6);
    for (size_t j = 0; j < 6; ++j) {
      std::uniform_real_distribution<double> u(0.9 * l.lower[j], 0.9 * l.upper[j]);
      q0[j] = u(rng);
      q1[j] = u(rng);
    }
    const JointTrajectory t = star::planning::jointSpaceTrajectory(q0, q1, l, 0.8, kPeriod);
    const double from = std::uniform_real_distribution<double>(0.0, t.duration())(rng);
    SCOPED_TRACE("trial " + std::to_string(trial) + ", stopped at " + std::to_string(from));
    const Braked b = brakeAt(t, from, l, brake);
    ASSERT_FALSE(b.samples.empty());
    worstRatio = std::max({worstRatio, b.worstV, b.worstA, b.worstJ});
    EXPECT_LE(b.worstV, kScale + 1e-9);
    EXPECT_LE(b.worstA, kScale + 1e-9);
    EXPECT_LE(b.worstJ, kScale + 1e-9);
    // On the segment, forward only, at rest at the end.
    double along = -1;
    size_t far = 0;  // the joint that moves most: its fraction says where on the segment
    for (size_t j = 1; j < 6; ++j)
      if (std::fabs(q1[j] - q0[j]) > std::fabs(q1[far] - q0[far])) far = j;
    for (const Sample& s : b.samples) {
      const double f = (s.q[far] - q0[far]) / (q1[far] - q0[far]);
      for (size_t j = 0; j < 6; ++j) ASSERT_NEAR(s.q[j], q0[j] + f * (q1[j] - q0[j]), 1e-9);
      ASSERT_GE(f, along - 1e-12);
      ASSERT_LE(f, 1 + 1e-12);
      along = f;
    }
    for (size_t j = 0; j < 6; ++j) {
      EXPECT_EQ(b.samples.back().qd[j], 0.0);
      EXPECT_EQ(b.samples.back().qdd[j], 0.0);
    }
    // Against the fastest stop on the segment: its parameter's own jerk-limited stop from its
    // velocity and acceleration at the stop, within the tightest joint's limits over its share
    // of the segment (or the motion's own end, if that comes first).
    star::trajectory::TrajectorySampler at;
    std::vector<double> q, qd, qdd;
    at.sample(t, from, q, qd, qdd);
    star::trajectory::AxisLimits path{INFINITY, INFINITY, INFINITY};
    for (size_t j = 0; j < 6; ++j) {
      const double d = std::fabs(q1[j] - q0[j]);
      path.velocity = std::min(path.velocity, kScale * l.maxVelocity[j] / d);
      path.acceleration = std::min(path.acceleration, kScale * l.maxAcceleration[j] / d);
      path.jerk = std::min(path.jerk, kScale * l.maxJerk[j] / d);
    }
    const double d = q1[far] - q0[far];
    star::trajectory::JerkLimitedProfile best;
    ASSERT_TRUE(star::trajectory::JerkLimitedProfile::stopFrom(
                    qd[far] / d, std::clamp(qdd[far] / d, -path.acceleration, path.acceleration),
                    path, best)
                    .ok());
    const double fastest = std::min(best.duration(), t.duration() - from);
    // Sampled once a period, a brake may end within a period of its start.
    EXPECT_GE(brake.duration() + kPeriod, fastest);
    const double over = (brake.duration() - fastest) / std::max(fastest, 0.05);
    slowest = std::max(slowest, over);
  }
  EXPECT_GT(worstRatio, 0.98) << "the brakes do not use their limits";
  RecordProperty("most_over_the_fastest_stop", std::to_string(slowest));
  EXPECT_LT(slowest, 1e-6) << "on a segment the brake is the fastest stop there is";
}

// Joints 1 and 2 on a circle of 0.5 rad, its angle moving 2 rad along the jerk-limited profile
// of `limits`, a point every period with its velocities.
JointTrajectory alongACircle(const star::trajectory::AxisLimits& limits) {
  star::trajectory::JerkLimitedProfile angle;
  EXPECT_TRUE(star::trajectory::JerkLimitedProfile::restToRest(2.0, limits, angle).ok());
  JointTrajectory t;
  for (double time = 0;; time += kPeriod) {
    const double at = std::min(time, angle.duration());
    const star::trajectory::AxisState a = angle.at(at);
    star::manipulation_msgs::JointTrajectoryPoint p;
    p.positions = {0.5 * std::cos(a.position), 0.5 * std::sin(a.position), 0, 0, 0, 0};
    p.velocities = {-0.5 * std::sin(a.position) * a.velocity,
                    0.5 * std::cos(a.position) * a.velocity,
                    0,
                    0,
                    0,
                    0};
    p.time_from_start = at;
    t.points.push_back(p);
    if (at >= angle.duration()) break;
  }
  return t;
}

// A curved path (joints 1 and 2 on a circle of 0.5 rad, the angle along a jerk-limited profile,
// points every 10 ms): the brake keeps to the circle, within the limits, forward only, and ends
// at rest, wherever it starts.
TEST(PathBrake, OnACurvedPathTheBrakeKeepsToThePathAndTheLimits) {
  const star::JointLimits l = prob3();
  const JointTrajectory t = alongACircle({1.5, 2.0, 15.0});
  PathBrake brake;
  for (double from = 0.05; from < t.duration(); from += 0.173) {
    SCOPED_TRACE("stopped at " + std::to_string(from));
    const Braked b = brakeAt(t, from, l, brake);
    EXPECT_LE(b.worstV, kScale + 1e-9);
    EXPECT_LE(b.worstA, kScale + 1e-9);
    EXPECT_LE(b.worstJ, kScale + 1e-9);
    double along = -1;
    for (const Sample& s : b.samples) {
      ASSERT_NEAR(std::hypot(s.q[0], s.q[1]), 0.5, 1e-5);
      const double a = std::atan2(s.q[1], s.q[0]);
      ASSERT_GE(a, along - 1e-9);
      along = a;
    }
    EXPECT_EQ(b.samples.back().qd[0], 0.0);
    EXPECT_EQ(b.samples.back().qdd[1], 0.0);
    EXPECT_LT(brake.duration(), 1.5) << "a brake, not the rest of the path";
  }
}

// The same curve at a tenth of its speed (what a low speed_scale gives): the brake still
// decelerates within the limits, however slowly the path is followed; it is not at rest at once.
TEST(PathBrake, OnASlowPathTheBrakeStillDecelerates) {
  const star::JointLimits l = prob3();
  const JointTrajectory t = alongACircle({0.3, 0.4, 2.0});
  PathBrake brake;
  const Braked b = brakeAt(t, 0.5 * t.duration(), l, brake);
  EXPECT_LE(b.worstA, kScale + 1e-9);
  EXPECT_GT(brake.duration(), 0.05) << "a jump to rest is no brake";
}

TEST(PathBrake, AtTheEndThereIsNothingToBrake) {
  const star::JointLimits l = prob3();
  const JointTrajectory t = star::planning::jointSpaceTrajectory(
      std::vector<double>(6, 0.0), {0.5, 0.2, 0.1, 0, 0, 0}, l, 0.8, kPeriod);
  PathBrake brake;
  ASSERT_TRUE(brake.plan(t, t.duration(), std::vector<double>(6, 0.0), l, kScale, kPeriod).ok());
  EXPECT_EQ(brake.duration(), 0.0);
  std::vector<double> q, qd, qdd;
  brake.sample(t, 0.1, q, qd, qdd);
  EXPECT_EQ(q, t.points.back().positions);
  EXPECT_EQ(qd, std::vector<double>(6, 0.0));
}

TEST(PathBrake, BadInputIsANamedRefusal) {
  const star::JointLimits l = prob3();
  const JointTrajectory t = star::planning::jointSpaceTrajectory(
      std::vector<double>(6, 0.0), {0.5, 0.2, 0.1, 0, 0, 0}, l, 0.8, kPeriod);
  const std::vector<double> rest(6, 0.0);
  PathBrake brake;
  EXPECT_EQ(brake.plan(JointTrajectory{}, 0, rest, l, kScale, kPeriod).status,
            BrakeStatus::BadInput);
  for (double period : {0.0, -0.01, double(NAN), double(INFINITY)})
    EXPECT_EQ(brake.plan(t, 0.1, rest, l, kScale, period).status, BrakeStatus::BadInput);
  EXPECT_EQ(brake.plan(t, 0.1, rest, l, 0.0, kPeriod).status, BrakeStatus::BadInput);
  star::JointLimits fewer = l;
  fewer.maxAcceleration.pop_back();
  EXPECT_THAT(brake.plan(t, 0.1, rest, fewer, kScale, kPeriod).message,
              ::testing::HasSubstr("another size"));
  EXPECT_EQ(brake.plan(t, 0.1, std::vector<double>(5, 0.0), l, kScale, kPeriod).status,
            BrakeStatus::BadInput);
}

}  // namespace
