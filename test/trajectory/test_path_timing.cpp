// PathTiming's refined points: on the parabola through the three nearest points, except where
// that parabola leaves a joint's range, where they lie on the chord the planner checked.
#include <gtest/gtest.h>

#include <cmath>

#include "star/JointLimits.hpp"
#include "star/trajectory/PathTiming.hpp"

namespace {

using star::trajectory::PathTiming;

// One joint whose upper limit is 1: the points 0.9, 0.99, 0.5 (at s = 0, 1, 2) lie within it,
// the parabola through them peaks at 1.0245 (s = 0.655) between the first two. The path starts
// at rest, so its first segments are slow and get points added.
TEST(PathTimingRefine, APointThatTheParabolaWouldPutPastALimitLiesOnTheChord) {
  star::JointLimits limits;
  limits.lower = {-1};
  limits.upper = {1};
  limits.maxVelocity = {10};
  limits.maxAcceleration = {100};
  limits.maxJerk = {1000};
  PathTiming timing;
  timing.setJointLimits(limits, 1.0);
  timing.setPathLimits({1, 1, 10});
  timing.points() = {0.9, 0.99, 0.5, 0.2};
  timing.s() = {0, 1, 2, 3};
  timing.refineSlowSegments(0.01);
  ASSERT_GT(timing.count(), 4u) << "nothing refined";
  const auto parabola = [](double s) { return 0.9 + 0.38 * s - 0.29 * s * s; };
  bool chord = false, curved = false;
  for (size_t i = 0; i < timing.count(); ++i) {
    const double s = timing.s()[i], q = timing.point(i)[0];
    EXPECT_LE(q, 1.0) << "refined point at s = " << s;
    if (s > 0 && s < 1 && parabola(s) > 1) {
      EXPECT_NEAR(q, 0.9 + 0.09 * s, 1e-12) << "not on the chord at s = " << s;
      chord = true;
    }
    // Within the range the parabola is kept (between s = 1 and 2 its three points are 0 to 2).
    if (s > 1 && s < 2) {
      EXPECT_NEAR(q, parabola(s), 1e-12) << "the parabola was dropped at s = " << s;
      curved = true;
    }
  }
  EXPECT_TRUE(chord) << "no refined point where the parabola passes the limit";
  EXPECT_TRUE(curved);
}

}  // namespace
