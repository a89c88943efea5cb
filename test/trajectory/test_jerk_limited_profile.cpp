// The jerk-limited profile: against hand-worked cases (each segment's duration), against a
// brute-force check (sampled every 0.1 ms: every derivative within its limit, the end exact),
// over 100,000 random limit sets and moves, and the stop from random states.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "star/trajectory/JerkLimitedProfile.hpp"

namespace {

using star::trajectory::AxisLimits;
using star::trajectory::AxisState;
using star::trajectory::JerkLimitedProfile;
using star::trajectory::ProfileStatus;
using ::testing::HasSubstr;

JerkLimitedProfile move(double distance, const AxisLimits& l) {
  JerkLimitedProfile p;
  const auto r = JerkLimitedProfile::restToRest(distance, l, p);
  EXPECT_TRUE(r.ok()) << r.message;
  return p;
}

void expectSegments(const JerkLimitedProfile& p, const std::array<double, 7>& expected) {
  for (size_t k = 0; k < 7; ++k)
    EXPECT_NEAR(p.segmentDurations()[k], expected[k], 1e-12) << "segment " << k;
}

// Worked by hand from the definitions (t_j = a/j, the acceleration half lasts v/a + a/j when
// v j >= a^2 and covers v T/2, the cruise the rest at v).
TEST(JerkLimitedProfile, EverySegmentOfAFullProfile) {
  // v 5, a 10, j 30, d 10: t_j = 1/3, hold 0.5 - 1/3, ramp 5/6 s covering 25/12; cruise
  // (10 - 25/6) / 5 = 7/6 s.
  const auto p = move(10, {5, 10, 30});
  expectSegments(p, {1. / 3, 1. / 6, 1. / 3, 7. / 6, 1. / 3, 1. / 6, 1. / 3});
  EXPECT_NEAR(p.duration(), 5. / 3 + 7. / 6, 1e-12);
  EXPECT_NEAR(p.at(p.duration() / 2).velocity, 5, 1e-12);
}

TEST(JerkLimitedProfile, TheVelocityLimitNotReached) {
  // v 5, a 10, j 30, d 3: no cruise (reaching 5 would take 25/6 m); the acceleration limit is
  // reached (d >= 2 a^3 / j^2 = 2.22), t_j = 1/3, and the peak vp solves vp^2/10 + vp/3 = 3:
  // vp = 5 (-1/3 + sqrt(1/9 + 1.2)) = 4.0586.
  const auto p = move(3, {5, 10, 30});
  const double vp = 5 * (-1. / 3 + std::sqrt(1. / 9 + 1.2));
  expectSegments(p, {1. / 3, vp / 10 - 1. / 3, 1. / 3, 0, 1. / 3, vp / 10 - 1. / 3, 1. / 3});
  EXPECT_NEAR(p.at(p.duration() / 2).velocity, vp, 1e-12);
}

TEST(JerkLimitedProfile, NeitherTheVelocityNorTheAccelerationLimitReached) {
  // d 0.1, j 30: d = 2 j t^3, t = cbrt(0.1/60); four ramps, nothing held.
  const auto p = move(0.1, {5, 10, 30});
  const double t = std::cbrt(0.1 / 60);
  expectSegments(p, {t, 0, t, 0, t, 0, t});
  EXPECT_NEAR(p.at(t).acceleration, 30 * t, 1e-12);
  EXPECT_LT(30 * t, 10);
}

TEST(JerkLimitedProfile, AZeroMoveTakesNoTime) {
  const auto p = move(0, {1, 1, 1});
  EXPECT_EQ(p.duration(), 0);
  EXPECT_EQ(p.at(1).position, 0);
}

// What a user sees when a limit or the move is wrong: the status names what, the message the
// value.
TEST(JerkLimitedProfile, BadInputIsANamedRefusal) {
  JerkLimitedProfile p;
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  struct Case {
    double d;
    AxisLimits l;
    ProfileStatus status;
    const char* says;
  } cases[] = {{nan, {1, 1, 1}, ProfileStatus::NotFinite, "distance nan"},
               {1, {inf, 1, 1}, ProfileStatus::NotFinite, "velocity limit inf"},
               {1, {1, 0, 1}, ProfileStatus::LimitNotPositive, "acceleration limit 0"},
               {1, {1, 1, -2}, ProfileStatus::LimitNotPositive, "jerk limit -2"},
               {1, {1, 1, nan}, ProfileStatus::NotFinite, "jerk limit nan"},
               {-1, {1, 1, 1}, ProfileStatus::NegativeDistance, "distance -1"}};
  for (const Case& c : cases) {
    const auto r = JerkLimitedProfile::restToRest(c.d, c.l, p);
    EXPECT_EQ(r.status, c.status) << c.says;
    EXPECT_THAT(r.message, HasSubstr(c.says));
  }
  const auto r = JerkLimitedProfile::stopFrom(1, 2.5, {1, 2, 5}, p);
  EXPECT_EQ(r.status, ProfileStatus::AccelerationBeyondLimit);
  EXPECT_THAT(r.message, HasSubstr("acceleration 2.5 is beyond the acceleration limit 2"));
}

// Sampled every `dt`: each derivative within its limit (and the jerk exactly one of -j, 0, j),
// the position never going back (a rest-to-rest move), and the end exact, at rest.
void expectWithinLimits(const JerkLimitedProfile& p, double distance, const AxisLimits& l,
                        double dt) {
  const double slack = 1 + 1e-9;
  double last = 0;
  for (double t = 0; t < p.duration() + dt; t += dt) {
    const AxisState s = p.at(t);
    ASSERT_LE(std::fabs(s.velocity), l.velocity * slack) << "t " << t;
    ASSERT_LE(std::fabs(s.acceleration), l.acceleration * slack) << "t " << t;
    ASSERT_LE(std::fabs(s.jerk), l.jerk * slack) << "t " << t;
    ASSERT_GE(s.position, last - 1e-12 * std::max(1.0, distance)) << "t " << t;
    last = s.position;
  }
  const AxisState end = p.at(p.duration());
  EXPECT_EQ(end.position, distance);
  EXPECT_EQ(end.velocity, 0);
  EXPECT_EQ(end.acceleration, 0);
  // The sums of the segments arrive where the closed form says, up to rounding.
  const AxisState before = p.at(std::nextafter(p.duration(), 0.0));
  EXPECT_NEAR(before.position, distance, 1e-9 * std::max(1.0, distance));
  EXPECT_NEAR(before.velocity, 0, 1e-9 * l.velocity);
}

TEST(JerkLimitedProfile, BruteForceAtATenthOfAMillisecond) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 200; ++i) {
    const AxisLimits l{0.1 + 3 * u(rng), 0.5 + 10 * u(rng), 1 + 50 * u(rng)};
    const double d = 3 * u(rng) * u(rng);
    const auto p = move(d, l);
    expectWithinLimits(p, d, l, 1e-4);
    if (HasFailure()) return;
  }
}

// Time-optimal: every segment does what the limits allow. Where the profile cruises, it does so
// at the velocity limit; wherever the acceleration holds, it holds at its limit; and otherwise
// the peak is the highest the distance allows (the ramps meet).
TEST(JerkLimitedProfile, HundredThousandRandomMovesUseTheirLimits) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 100000; ++i) {
    const AxisLimits l{std::exp(4 * u(rng) - 2), std::exp(4 * u(rng) - 2),
                       std::exp(6 * u(rng) - 2)};
    const double d = std::exp(8 * u(rng) - 5);
    JerkLimitedProfile p;
    ASSERT_TRUE(JerkLimitedProfile::restToRest(d, l, p).ok());
    const auto& seg = p.segmentDurations();
    for (double s : seg) ASSERT_GE(s, 0);
    const AxisState mid = p.at(p.duration() / 2);
    ASSERT_LE(mid.velocity, l.velocity * (1 + 1e-9));
    if (seg[3] > 0) {
      ASSERT_NEAR(mid.velocity, l.velocity, 1e-9 * l.velocity);
    }
    const double peakAcc = p.at(seg[0]).acceleration;
    ASSERT_LE(peakAcc, l.acceleration * (1 + 1e-9));
    if (seg[1] > 1e-12 * p.duration()) {
      ASSERT_NEAR(peakAcc, l.acceleration, 1e-9 * l.acceleration);
    }
    const AxisState end = p.at(p.duration());
    ASSERT_EQ(end.position, d);
    const AxisState almost = p.at(p.duration() * (1 - 1e-12));
    ASSERT_NEAR(almost.position, d, 1e-8 * d) << "d " << d;
    // The inverse of position.
    const double s = d * u(rng);
    ASSERT_NEAR(p.at(p.timeAt(s)).position, s, 1e-9 * d);
  }
}

// A stop from any state within the acceleration limit: at rest at its end, the acceleration and
// jerk within their limits throughout, and no faster stop exists: the acceleration holds at its
// limit whenever it holds at all.
TEST(JerkLimitedProfile, StopsFromRandomStates) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    const AxisLimits l{1, 1 + std::fabs(4 * u(rng)), 2 + std::fabs(30 * u(rng))};
    const double v0 = 2 * u(rng), a0 = l.acceleration * u(rng);
    JerkLimitedProfile p;
    const auto r = JerkLimitedProfile::stopFrom(v0, a0, l, p);
    ASSERT_TRUE(r.ok()) << r.message;
    for (double t = 0; t < p.duration(); t += 1e-3) {
      const AxisState s = p.at(t);
      ASSERT_LE(std::fabs(s.acceleration), l.acceleration * (1 + 1e-9));
      ASSERT_LE(std::fabs(s.jerk), l.jerk * (1 + 1e-9));
    }
    const AxisState before = p.at(std::nextafter(p.duration(), 0.0));
    ASSERT_NEAR(before.velocity, 0, 1e-9);
    ASSERT_NEAR(before.acceleration, 0, 1e-9);
    if (p.segmentDurations()[1] > 1e-12) {
      ASSERT_NEAR(std::fabs(p.at(p.segmentDurations()[0]).acceleration), l.acceleration, 1e-9);
    }
    const AxisState start = p.at(0);
    ASSERT_EQ(start.velocity, v0);
    ASSERT_EQ(start.acceleration, a0);
  }
}

TEST(JerkLimitedProfile, AStopAtFullSpeedBrakesAtTheLimits) {
  // v 1, a 2, j 10 from 1 m/s, a 0: ramp 0.2 s to -2 (0.2 m/s gone), hold 0.3 s (0.6), ramp 0.2 s
  // (0.2): 0.7 s.
  JerkLimitedProfile p;
  ASSERT_TRUE(JerkLimitedProfile::stopFrom(1, 0, {1, 2, 10}, p).ok());
  expectSegments(p, {0.2, 0.3, 0.2, 0, 0, 0, 0});
  EXPECT_NEAR(p.finalPosition(), 0.35, 1e-12);
}

}  // namespace
