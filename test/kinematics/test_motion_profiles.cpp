// The trapezoid profile (against KDL's VelocityProfile_Trap, the profile it replaced, as an
// independent reference) and the joint-space move built on it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <kdl/velocityprofile_trap.hpp>

#include <cmath>

#include "Prob3Reference.hpp"
#include "star/planning/JointMotion.hpp"
#include "star/trajectory/Sampling.hpp"
#include "star/trajectory/TrapezoidProfile.hpp"

namespace {

using star::trajectory::TrapezoidProfile;

struct ProfileCase {
  double distance, speed, acceleration;
  bool triangle;
};

void PrintTo(const ProfileCase& c, std::ostream* os) {
  *os << c.distance << " at up to " << c.speed << " and " << c.acceleration;
}

class Trapezoid : public ::testing::TestWithParam<ProfileCase> {};

TEST_P(Trapezoid, MatchesKdlsTrapezoidEverywhere) {
  const ProfileCase& c = GetParam();
  const TrapezoidProfile p(c.distance, c.speed, c.acceleration);
  KDL::VelocityProfile_Trap kdl(c.speed, c.acceleration);
  kdl.SetProfile(0, c.distance);
  EXPECT_NEAR(p.duration(), kdl.Duration(), 1e-12);
  EXPECT_EQ(p.peakSpeed() < c.speed, c.triangle);
  for (int i = 0; i <= 1000; ++i) {
    const double t = p.duration() * i / 1000.0;
    ASSERT_NEAR(p.position(t), kdl.Pos(t), 1e-12) << t;
    ASSERT_NEAR(p.speed(t), kdl.Vel(t), 1e-12) << t;
    ASSERT_LE(p.speed(t), c.speed + 1e-12) << t;
  }
  EXPECT_EQ(p.position(-1), 0.0);
  EXPECT_EQ(p.position(p.duration() + 1), c.distance);
}

TEST_P(Trapezoid, TimeAtIsTheExactInverseOfPosition) {
  const ProfileCase& c = GetParam();
  const TrapezoidProfile p(c.distance, c.speed, c.acceleration);
  double previous = -1;
  for (int i = 0; i <= 1000; ++i) {
    const double s = c.distance * i / 1000.0;
    const double t = p.timeAt(s);
    ASSERT_GT(t, previous) << s;  // strictly increasing: a waypoint's time is unique
    ASSERT_NEAR(p.position(t), s, 1e-12) << s;
    previous = t;
    const double time = p.duration() * i / 1000.0;
    ASSERT_NEAR(p.timeAt(p.position(time)), time, 1e-7) << time;  // sqrt near the rests
  }
  EXPECT_EQ(p.timeAt(0), 0.0);
  EXPECT_NEAR(p.timeAt(c.distance), p.duration(), 1e-12);
  EXPECT_EQ(p.timeAt(2 * c.distance), p.timeAt(c.distance));  // clamped
}

INSTANTIATE_TEST_SUITE_P(Shapes, Trapezoid,
                         ::testing::Values(ProfileCase{1.0, 0.5, 1.0, false},  // cruises 1.5 s
                                           ProfileCase{0.3, 0.25, 0.5, false},
                                           ProfileCase{0.1, 1.0, 1.0, true},
                                           ProfileCase{0.1, 0.5, 2.0, true},
                                           // just reaches the top speed: both shapes at once
                                           ProfileCase{0.125, 0.5, 2.0, false}));

TEST(TrapezoidProfile, AZeroDistanceTakesNoTime) {
  const TrapezoidProfile p(0, 1, 1);
  EXPECT_EQ(p.duration(), 0.0);
  EXPECT_EQ(p.position(1), 0.0);
  EXPECT_EQ(p.speed(0), 0.0);
  EXPECT_EQ(p.timeAt(0), 0.0);
}

TEST(TrapezoidProfile, KnownTrapezoid) {
  const TrapezoidProfile p(1.0, 0.5, 1.0);  // 0.5 s ramps of 0.125, 1.5 s at 0.5
  EXPECT_DOUBLE_EQ(p.duration(), 2.5);
  EXPECT_DOUBLE_EQ(p.position(0.5), 0.125);
  EXPECT_DOUBLE_EQ(p.position(2.0), 0.875);
  EXPECT_DOUBLE_EQ(p.timeAt(0.5), 1.25);
  EXPECT_DOUBLE_EQ(p.speed(1.0), 0.5);
}

star::JointLimits prob3Limits() {
  star::JointLimits l;
  l.lower.assign(prob3ref::kLower.begin(), prob3ref::kLower.end());
  l.upper.assign(prob3ref::kUpper.begin(), prob3ref::kUpper.end());
  l.maxVelocity.assign(prob3ref::kMaxVelocity.begin(), prob3ref::kMaxVelocity.end());
  l.maxAcceleration.assign(prob3ref::kMaxAcceleration.begin(), prob3ref::kMaxAcceleration.end());
  return l;
}

TEST(JointMotion, StaysWithinTheLimitsItMayUseAndEndsAtRestOnTheGoal) {
  const star::JointLimits limits = prob3Limits();
  const std::vector<double> q0 = {0, 0.3, 1.3, 0, 1.5, 0}, q1 = {1.5, -0.5, 0.4, 2.0, -1.0, 2.5};
  const double margin = 0.8, dt = 0.01;
  const auto t = star::planning::jointSpaceTrajectory(q0, q1, limits, margin, dt);
  ASSERT_GE(t.points.size(), 3u);
  EXPECT_EQ(t.points.front().positions, q0);
  EXPECT_EQ(t.points.back().positions, q1);
  for (double v : t.points.front().velocities) EXPECT_EQ(v, 0.0);
  for (double v : t.points.back().velocities) EXPECT_EQ(v, 0.0);
  double fastest = 0, hardest = 0;  // of the joints: speed, acceleration relative to their margin
  for (size_t i = 0; i < t.points.size(); ++i) {
    const auto& p = t.points[i];
    if (i + 1 < t.points.size()) {
      EXPECT_NEAR(p.time_from_start, dt * double(i), 1e-12);
    }
    for (size_t j = 0; j < 6; ++j) {
      const double used = std::fabs(p.velocities[j]) / (margin * limits.maxVelocity[j]);
      EXPECT_LE(used, 1 + 1e-9) << "point " << i << " joint " << j;
      fastest = std::max(fastest, used);
      if (i == 0) continue;
      const auto& before = t.points[i - 1];
      const double dtStep = p.time_from_start - before.time_from_start;
      const double acc = std::fabs(p.velocities[j] - before.velocities[j]) / dtStep;
      EXPECT_LE(acc, margin * limits.maxAcceleration[j] * (1 + 1e-9))
          << "point " << i << " joint " << j;
      hardest = std::max(hardest, acc / (margin * limits.maxAcceleration[j]));
    }
  }
  // The tightest joint uses all it may: the move is as fast as the limits allow. The same
  // fraction of both limits (LimitMargin, as a line uses it), not its square for accelerations.
  EXPECT_NEAR(fastest, 1.0, 1e-9);
  EXPECT_GT(hardest, 0.99);
}

// With jerk limits the move is jerk-limited: every joint on the segment at every point (one
// fraction s of the way for all), and each joint's speed, acceleration and jerk within the margin
// of its limits (finite differences of the points: averages of the true values, so within them
// too); the tightest joint uses its jerk limit, and the move takes the segment's time-optimal
// duration, a little longer than the trapezoid's.
TEST(JointMotion, WithJerkLimitsEveryJointIsOnTheSegmentWithinItsJerkLimit) {
  star::JointLimits limits = prob3Limits();
  for (double a : limits.maxAcceleration) limits.maxJerk.push_back(10 * a);
  const std::vector<double> q0 = {0, 0.3, 1.3, 0, 1.5, 0}, q1 = {1.5, -0.5, 0.4, 2.0, -1.0, 2.5};
  const double margin = 0.8, dt = 0.01;
  const auto t = star::planning::jointSpaceTrajectory(q0, q1, limits, margin, dt);
  ASSERT_GE(t.points.size(), 3u);
  EXPECT_EQ(t.points.back().positions, q1);
  double jerkUsed = 0;
  std::vector<double> acc(6, 0.0);  // of the previous step
  double previousStep = 0;
  // Steps are dt, and shorter where the jerk changes (a point there keeps the driver's cubic on
  // the profile): the jerk estimate divides by the distance between the steps' middles.
  for (size_t i = 1; i < t.points.size(); ++i) {
    const auto& p = t.points[i];
    const auto& before = t.points[i - 1];
    const double h = p.time_from_start - before.time_from_start;
    ASSERT_GT(h, 0) << "point " << i;
    ASSERT_LE(h, dt + 1e-12) << "point " << i;
    const double s = (p.positions[0] - q0[0]) / (q1[0] - q0[0]);
    for (size_t j = 0; j < 6; ++j) {
      EXPECT_NEAR(p.positions[j], q0[j] + s * (q1[j] - q0[j]), 1e-12) << "point " << i;
      const double v = (p.positions[j] - before.positions[j]) / h;
      EXPECT_LE(std::fabs(v), margin * limits.maxVelocity[j] * (1 + 1e-9));
      const double a = (p.velocities[j] - before.velocities[j]) / h;
      EXPECT_LE(std::fabs(a), margin * limits.maxAcceleration[j] * (1 + 1e-9));
      if (i > 1) {
        const double jerk = std::fabs(a - acc[j]) / (0.5 * (h + previousStep));
        EXPECT_LE(jerk, margin * limits.maxJerk[j] * (1 + 1e-6)) << "point " << i;
        jerkUsed = std::max(jerkUsed, jerk / (margin * limits.maxJerk[j]));
      }
      acc[j] = a;
    }
    previousStep = h;
  }
  EXPECT_GT(jerkUsed, 0.95);
  star::JointLimits noJerk = limits;
  noJerk.maxJerk.clear();
  const auto trapezoid = star::planning::jointSpaceTrajectory(q0, q1, noJerk, margin, dt);
  EXPECT_GT(t.duration(), trapezoid.duration());
  EXPECT_LT(t.duration(), trapezoid.duration() + 0.3);
}

TEST(JointMotion, AlreadyThereIsOnePointAtRest) {
  const std::vector<double> q = {0, 0.3, 1.3, 0, 1.5, 0};
  const auto t = star::planning::jointSpaceTrajectory(q, q, prob3Limits(), 0.8, 0.01);
  ASSERT_EQ(t.points.size(), 1u);
  EXPECT_EQ(t.points[0].positions, q);
  EXPECT_EQ(t.points[0].velocities, std::vector<double>(6, 0.0));
}

TEST(JointMotion, ScaleTimeStretchesTheSamePath) {
  const std::vector<double> q0(6, 0.0), q1 = {0.5, 0, 0, 0, 0, 0};
  auto t = star::planning::jointSpaceTrajectory(q0, q1, prob3Limits(), 1.0, 0.01);
  const auto original = t;
  star::trajectory::scaleTime(t, 0.5);
  ASSERT_EQ(t.points.size(), original.points.size());
  for (size_t i = 0; i < t.points.size(); ++i) {
    EXPECT_DOUBLE_EQ(t.points[i].time_from_start, 2 * original.points[i].time_from_start);
    EXPECT_EQ(t.points[i].positions, original.points[i].positions);
    EXPECT_DOUBLE_EQ(t.points[i].velocities[0], 0.5 * original.points[i].velocities[0]);
  }
}

}  // namespace
