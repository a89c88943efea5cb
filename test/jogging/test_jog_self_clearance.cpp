// The arm's own links as obstacles of a jog (docs/jogging.md, "Its own links"): from the ready
// pose a jog along a base axis slows for two of the arm's own links only once they are within
// JogSelfSlowdownClearance (2 cm), not within the obstacles' 5 cm, and stops where it did.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "JogRig.hpp"

namespace {

using star::jogging::JogCause;
using star::jogging::JogState;
using star::manipulation_msgs::JogCommand;
using startest::JogRig;

// The ready pose: the tool pointing down, tcp at (0.395, 0, 0.214) m (docs/configuration.md).
const std::vector<double> kReady = {0, 0.3, 1.3, 0, 1.5415927, 0};

bool selfPair(JogRig& rig, const star::jogging::JogStep& s) {
  const std::string a = rig.collision()->bodyName(s.first), b = rig.collision()->bodyName(s.second);
  return a.rfind("scene:", 0) != 0 && b.rfind("scene:", 0) != 0;  // two of the arm's bodies
}

struct AxisRun {
  double travelled = 0;          // m of the tool until the first slowing by a self pair (or all)
  double clearanceAtSlow = NAN;  // m, the pair's clearance when it first slowed the jog
  std::string pair;
  int slowedSteps = 0;
  double total = 0;          // m of the tool in the run
  double lowest = INFINITY;  // the smallest clearance on the way
  star::jogging::JogStep end;
};

// `steps` periods of a base-frame jog along `axis` (0..2, sign `sign`) at `speed` from kReady.
AxisRun jogAlong(int axis, double sign, double speed, star::jogging::JogSettings settings = {},
                 int steps = 200) {
  JogRig rig(true, settings);
  EXPECT_TRUE(rig.start(kReady)) << rig.status.message();
  std::array<double, 6> t{};
  t[static_cast<size_t>(axis)] = sign * 0.25;  // m/s at speed 1: the page's button
  const JogCommand c = startest::twist(JogCommand::Frame::Base, t, speed);
  AxisRun out;
  star::Transform3D start, now;
  rig.kinematics().computeDirectKinematics(kReady, start);
  for (int k = 0; k < steps; ++k) {
    rig.run(1, [&](int) { return &c; });
    const auto& r = rig.records.back();
    rig.kinematics().computeDirectKinematics(r.q, now);
    out.lowest = std::min(out.lowest, r.clearance);
    const bool self = r.step.cause == JogCause::Obstacle && selfPair(rig, r.step) &&
                      r.step.state != JogState::Moving;
    if (self) ++out.slowedSteps;
    if (self && std::isnan(out.clearanceAtSlow)) {
      out.clearanceAtSlow = r.clearance;
      out.pair = rig.collision()->bodyName(r.step.first) + " and " +
                 rig.collision()->bodyName(r.step.second);
      out.travelled = star::positionDistance(now, start);
    }
  }
  out.total = star::positionDistance(now, start);
  if (std::isnan(out.clearanceAtSlow)) out.travelled = out.total;
  out.end = rig.records.back().step;
  return out;
}

star::jogging::JogSettings selfBand(double band) {
  star::jogging::JogSettings s;
  s.selfSlowdownClearance = band;
  return s;
}

// The table of docs/jogging.md: each base axis from the ready pose at full speed and at the
// page's 25 %, with the self band at 2 cm (the default) and at the obstacles' 5 cm. The narrower
// band never slows a jog earlier, it stops within 1 cm of where the wide one did (+x at full
// speed: 6.6 mm sooner, braked from a later and faster approach) (the stop is
// JogStopClearance's), and nothing goes below the padding.
TEST(JogSelfClearance, FromTheReadyPoseTheNarrowBandSlowsNoJogEarlierAndStopsWhereTheWideOneDid) {
  const char* names[] = {"x", "y", "z"};
  for (double speed : {1.0, 0.25})
    for (int axis = 0; axis < 3; ++axis)
      for (double sign : {1.0, -1.0}) {
        const AxisRun narrow = jogAlong(axis, sign, speed),
                      wide = jogAlong(axis, sign, speed, selfBand(0.05));
        std::printf(
            "%3.0f %% %s%s: slowed by its own links after %.3f m (5 cm band: %.3f m, %s), "
            "%.3f m in 2 s (%.3f m), %s\n",
            100 * speed, sign > 0 ? "+" : "-", names[axis], narrow.travelled, wide.travelled,
            wide.pair.c_str(), narrow.total, wide.total, toString(narrow.end.state));
        EXPECT_GE(narrow.travelled, wide.travelled - 0.001) << names[axis];
        EXPECT_GE(narrow.total, wide.total - 0.01) << names[axis];
        EXPECT_GE(narrow.lowest, 0.0) << names[axis];
      }
}

// Jogging up from the ready pose folds the wrist: link 6 nears link 4, 3.4 cm apart (padded)
// before anything moves. At the page's 25 % the 5 cm band slowed the arm after about a
// centimetre; the 2 cm band lets it go at full speed until they are about 2 cm apart, and it
// still stops JogStopClearance before the padding.
TEST(JogSelfClearance, UpFromTheReadyPoseFullSpeedUntilLinksFourAndSixAreTwoCentimetresApart) {
  const AxisRun wide = jogAlong(2, 1, 0.25, selfBand(0.05));
  EXPECT_LT(wide.travelled, 0.02);
  const AxisRun narrow = jogAlong(2, 1, 0.25);
  EXPECT_GT(narrow.travelled, 0.05);
  EXPECT_EQ(narrow.pair, "prob3_link4 and prob3_link6");
  // Where braking would end is what slows it, a little ahead of where it is.
  EXPECT_LT(narrow.clearanceAtSlow, 0.025);
  EXPECT_GT(narrow.clearanceAtSlow, 0.015);
  EXPECT_GE(narrow.lowest, 0.005 - 1e-9);
}

// The self band at its edges: at most the obstacles' band (equal taken), above the stop.
TEST(JogSelfClearance, TheSelfBandAtItsEdges) {
  JogRig rig;
  ASSERT_TRUE(rig.start(kReady)) << rig.status.message();
  const auto configure = [&](double band) {
    star::jogging::JogSettings s = selfBand(band);
    return rig.controller.configure(s, rig.limits(), rig.kinematics(), rig.collision());
  };
  EXPECT_TRUE(configure(0.05).ok());
  EXPECT_FALSE(configure(std::nextafter(0.05, 1.0)).ok());
  EXPECT_TRUE(configure(std::nextafter(0.005, 1.0)).ok());
  const star::Status atStop = configure(0.005);
  EXPECT_FALSE(atStop.ok());
  EXPECT_THAT(atStop.message(), ::testing::HasSubstr("must be below JogSelfSlowdownClearance"));
}

}  // namespace
