// JOINT paths timed through their inner waypoints without a stop (planning::BlendedPath): sooner
// than stopping at each, every 10 ms sample judged collision-free by the independent reference
// (PlanningFixture.hpp), every joint within its velocity, acceleration and jerk limits on the
// segments the driver samples, a limit reached (the timing is tight, not merely safe); a blend
// that would cut a corner into a box is a stop at that waypoint, only there; the same seed, the
// same timing; and PathBrake stops a blended trajectory along its curve.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "PlanningFixture.hpp"
#include "star/planning/BlendedPath.hpp"
#include "star/planning/JointPath.hpp"
#include "star/trajectory/PathBrake.hpp"

namespace {

using namespace planningtest;
using star::manipulation_msgs::JointTrajectory;
using star::planning::BlendReport;
using star::planning::JointGoal;
using star::planning::JointPath;
using Path = std::vector<std::vector<double>>;

const std::vector<double> kLeft = {0.8, 0.3, 1.3, 0, 1.5415927, 0};
const std::vector<double> kRight = {-0.8, 0.3, 1.3, 0, 1.5415927, 0};
const Box kPost{"post", {0.08, 0.08, 0.45}, {0.40, 0, 0.225}};
const Box kBeam{"beam", {0.30, 0.50, 0.06}, {0.40, 0, 0.85}};
// Over the post: up (the shoulder back), across (the base), down; two corners of about 90
// degrees in joint space.
const Path kOverThePost = {
    kLeft, {0.8, -0.5, 1.3, 0, 1.5415927, 0}, {-0.8, -0.5, 1.3, 0, 1.5415927, 0}, kRight};

// The worst ratio of each joint's velocity, acceleration and jerk to the limit the motion may
// use (limitMargin of the kinematics' limits), over the cubic Hermite segments between the
// points as the driver samples them: twenty samples a segment, its ends included, and the jerk
// of each (constant on a cubic) from its end accelerations.
struct Ratios {
  double v = 0, a = 0, j = 0;
  double worst() const { return std::max({v, a, j}); }
};

Ratios limitRatios(const JointTrajectory& t, const star::JointLimits& l, double margin) {
  Ratios r;
  for (size_t i = 0; i + 1 < t.points.size(); ++i) {
    const auto& p0 = t.points[i];
    const auto& p1 = t.points[i + 1];
    const double h = p1.time_from_start - p0.time_from_start;
    EXPECT_GT(h, 0) << "point " << i;
    for (size_t j = 0; j < p0.positions.size(); ++j) {
      auto at = [&](double s) {
        return star::trajectory::hermite(p0.positions[j], p0.velocities[j], p1.positions[j],
                                         p1.velocities[j], h, s);
      };
      for (int k = 0; k <= 20; ++k) {
        const star::trajectory::JointSample q = at(k / 20.0);
        r.v = std::max(r.v, std::fabs(q.velocity) / (margin * l.maxVelocity[j]));
        r.a = std::max(r.a, std::fabs(q.acceleration) / (margin * l.maxAcceleration[j]));
      }
      const double jerk = (at(1).acceleration - at(0).acceleration) / h;
      r.j = std::max(r.j, std::fabs(jerk) / (margin * l.maxJerk[j]));
    }
  }
  return r;
}

// Within every limit, and one of them reached: with the limits scaled by 0.999 the trajectory
// would be refused somewhere.
void expectTightlyWithinLimits(const JointTrajectory& t, const star::ArmKinematicsInterface& k) {
  const Ratios r = limitRatios(t, k.limits(), k.limitMargin());
  EXPECT_LE(r.v, 1 + 1e-9);
  EXPECT_LE(r.a, 1 + 1e-9);
  EXPECT_LE(r.j, 1 + 1e-9);
  EXPECT_GT(r.worst(), 0.999) << "v " << r.v << " a " << r.a << " j " << r.j;
}

// Exactly from the first waypoint to the last, at rest at both ends, every position in limits.
void expectFromTo(const JointTrajectory& t, const Path& w, const star::JointLimits& l) {
  ASSERT_GE(t.points.size(), 2u);
  EXPECT_EQ(t.points.front().positions, w.front());
  EXPECT_EQ(t.points.back().positions, w.back());
  for (double v : t.points.front().velocities) EXPECT_EQ(v, 0);
  for (double v : t.points.back().velocities) EXPECT_EQ(v, 0);
  for (const auto& p : t.points) EXPECT_TRUE(star::checkJointLimits(l, p.positions).ok());
}

TEST(BlendedPath, OverAPostItIsSoonerThanStoppingAtEachWaypoint) {
  const std::vector<Box> boxes{kPost};
  Functionalities f = loadAll(writeScene("blend_post.xml", boxes));
  ASSERT_TRUE(f.ok());
  for (size_t i = 0; i + 1 < kOverThePost.size(); ++i)
    ASSERT_TRUE(f.c->checkMotion(kOverThePost[i], kOverThePost[i + 1]).clear()) << i;
  ASSERT_FALSE(f.c->checkMotion(kLeft, kRight).clear()) << "the direct path must collide";
  JointTrajectory t;
  BlendReport report;
  const star::Status st =
      star::planning::timeJointPathAround(*f.k, *f.c, kOverThePost, 0.01, t, report);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_TRUE(report.stops.empty());
  EXPECT_EQ(report.collidingBlends, 0u);
  const JointTrajectory stopping =
      star::planning::timeJointPath(kOverThePost, f.k->limits(), f.k->limitMargin(), 0.01);
  EXPECT_DOUBLE_EQ(report.stoppingDuration_s, stopping.duration());
  EXPECT_DOUBLE_EQ(report.duration_s, t.duration());
  EXPECT_LT(t.duration(), 0.95 * stopping.duration());
  expectFromTo(t, kOverThePost, f.k->limits());
  expectTightlyWithinLimits(t, *f.k);
  EXPECT_EQ(firstReferenceCollision(t, boxes), "");
  // It passes the inner waypoints without a stop: away from the ends, some joint always moves.
  for (size_t i = 1; i + 1 < t.points.size(); ++i) {
    const double at = t.points[i].time_from_start;
    if (at < 0.1 * t.duration() || at > 0.9 * t.duration()) continue;
    double speed = 0;
    for (double v : t.points[i].velocities) speed = std::max(speed, std::fabs(v));
    EXPECT_GT(speed, 0.05) << "slow at " << at << " s of " << t.duration();
  }
}

// The planner's path around a post under a beam, as the driver plans it: not slower than stopping
// at each waypoint, judged clear, within the limits with one reached.
TEST(BlendedPath, APlannedPathAroundAPostUnderABeam) {
  const std::vector<Box> boxes{kPost, kBeam};
  Functionalities f = loadAll(writeScene("blend_post_beam.xml", boxes));
  ASSERT_TRUE(f.ok());
  JointTrajectory t;
  JointPath path;
  const star::MotionPlanningResult r = star::planning::planJointMotionAround(
      *f.k, *f.c, *f.planner, kLeft, JointGoal::ofJoints(kRight), 0.01, t, path);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_GE(path.waypoints.size(), 3u);
  const JointTrajectory stopping =
      star::planning::timeJointPath(path.waypoints, f.k->limits(), f.k->limitMargin(), 0.01);
  EXPECT_LE(t.duration(), stopping.duration());
  EXPECT_DOUBLE_EQ(path.timing.stoppingDuration_s, stopping.duration());
  EXPECT_LT(path.timing.stops.size(), path.waypoints.size() - 2) << "it blends somewhere";
  expectFromTo(t, path.waypoints, f.k->limits());
  expectTightlyWithinLimits(t, *f.k);
  EXPECT_EQ(firstReferenceCollision(t, boxes), "");
}

// The configuration of `t` deepest inside the corner at waypoint 1 of w (whose two segments move
// joints 1 and 2 in turn): the blend's middle.
std::vector<double> deepestInCorner(const JointTrajectory& t, const Path& w) {
  std::vector<double> best;
  double depth = -1;
  for (const auto& p : t.points) {
    const double d = std::min(std::fabs(w[1][0] - p.positions[0]) / std::fabs(w[1][0] - w[0][0]),
                              std::fabs(w[1][1] - p.positions[1]) / std::fabs(w[2][1] - w[1][1]));
    if (d > depth) depth = d, best = p.positions;
  }
  return best;
}

// The point of the robot's surface at q farthest from the robot anywhere on the straight
// segments of w (by the reference model), and that distance.
Eigen::Vector3d farthestFromTheSegments(const std::vector<double>& q, const Path& w,
                                        double& distance) {
  std::vector<std::vector<collref::Placed>> along;
  for (size_t i = 0; i + 1 < w.size(); ++i)
    for (double f = 0; f <= 1.0; f += 0.01) {
      prob3ref::Q r;
      for (size_t j = 0; j < 6; ++j) r[j] = w[i][j] + f * (w[i + 1][j] - w[i][j]);
      along.push_back(collref::place(r, 0.0));
    }
  prob3ref::Q r;
  for (size_t j = 0; j < 6; ++j) r[j] = q[j];
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  distance = -1;
  for (const collref::Placed& p : collref::place(r, 0.0)) {
    if (p.shape.link == 0) continue;
    for (const Eigen::Vector3d& x : collref::samples(p, 0.01)) {
      double nearest = INFINITY;
      for (const auto& shapes : along)
        for (const collref::Placed& s : shapes)
          nearest = std::min(nearest, collref::pointDistance(s, x));
      if (nearest > distance) distance = nearest, best = x;
    }
  }
  return best;
}

// A 2 cm box where the blend at waypoint 1 of w puts the arm, as far as can be from the arm
// anywhere on w's straight segments (more than 5 cm); `free` gets w timed in an empty scene,
// blended everywhere. Empty when there is no such place.
std::vector<Box> boxInTheFirstCorner(const Path& w, const std::string& name,
                                     JointTrajectory& free) {
  Functionalities empty = loadAll(writeScene(name + "_empty.xml", {}));
  BlendReport report;
  if (!empty.ok() ||
      !star::planning::timeJointPathAround(*empty.k, *empty.c, w, 0.01, free, report))
    return {};
  EXPECT_TRUE(report.stops.empty()) << "in an empty scene it blends";
  double distance = 0;
  const Path corner(w.begin(), w.begin() + 3);
  const Eigen::Vector3d x = farthestFromTheSegments(deepestInCorner(free, corner), w, distance);
  EXPECT_GT(distance, 0.05) << "the blend's arm passes far from the segments' arm";
  if (!(distance > 0.05)) return {};
  return {{"crate", {0.02, 0.02, 0.02}, x}};
}

// The base, then the shoulder: a corner of about 90 degrees in joints 1 and 2.
const Path kCorner = {{-0.8, 0.3, 1.3, 0, 1.5415927, 0},
                      {1.2, 0.3, 1.3, 0, 1.5415927, 0},
                      {1.2, -1.2, 1.3, 0, 1.5415927, 0}};

// A path whose corner a blend would cut: a small box where the blend's arm passes, far from
// where the arm is on either straight segment. The check finds the blend colliding; the arm
// stops at that waypoint, and the trajectory is the one stopping there, clear.
TEST(BlendedPath, ABlendThatWouldCutACornerIntoABoxStopsThere) {
  const Path& w = kCorner;
  JointTrajectory free;
  const std::vector<Box> boxes = boxInTheFirstCorner(w, "blend_corner", free);
  ASSERT_FALSE(boxes.empty());
  Functionalities f = loadAll(writeScene("blend_corner.xml", boxes));
  ASSERT_TRUE(f.ok());
  ASSERT_TRUE(f.c->checkMotion(w[0], w[1]).clear());
  ASSERT_TRUE(f.c->checkMotion(w[1], w[2]).clear());
  ASSERT_NE(firstReferenceCollision(free, boxes), "") << "the blend cuts into the box";
  JointTrajectory t;
  BlendReport report;
  const star::Status st = star::planning::timeJointPathAround(*f.k, *f.c, w, 0.01, t, report);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(report.stops, std::vector<size_t>{1});
  EXPECT_EQ(report.collidingBlends, 1u);
  EXPECT_EQ(report.checks, 2u);
  EXPECT_DOUBLE_EQ(t.duration(), report.stoppingDuration_s);
  EXPECT_GT(t.duration(), free.duration());
  expectFromTo(t, w, f.k->limits());
  EXPECT_EQ(firstReferenceCollision(t, boxes), "");
  // It stops at the corner, exactly there.
  const auto atCorner = std::find_if(t.points.begin(), t.points.end(),
                                     [&](const auto& p) { return p.positions == w[1]; });
  ASSERT_NE(atCorner, t.points.end());
  for (double v : atCorner->velocities) EXPECT_EQ(v, 0);
}

// Only the corner that would collide stops: the other corner of the same path still blends.
TEST(BlendedPath, OnlyTheCollidingCornerStops) {
  Path w = kCorner;
  w.push_back({1.2, -1.2, 0.3, 0, 1.5415927, 0});  // then the elbow: a second corner
  JointTrajectory free, t;
  const std::vector<Box> boxes = boxInTheFirstCorner(w, "blend_corners", free);
  ASSERT_FALSE(boxes.empty());
  Functionalities f = loadAll(writeScene("blend_corners.xml", boxes));
  BlendReport report;
  ASSERT_TRUE(f.ok() && star::planning::timeJointPathAround(*f.k, *f.c, w, 0.01, t, report));
  EXPECT_EQ(report.stops, std::vector<size_t>{1});
  EXPECT_LT(t.duration(), report.stoppingDuration_s) << "the second corner still blends";
  EXPECT_EQ(firstReferenceCollision(t, boxes), "");
  // The stretch that stops is jointSpaceTrajectory's, whose samples reach up to 0.3 % beyond the
  // jerk the margin leaves (well within the arm's own limit); the blended one is exact.
  EXPECT_LE(limitRatios(t, f.k->limits(), f.k->limitMargin()).worst(), 1.003);
}

// A corner that turns by about 150 degrees in joint space (where the planner's path over a post
// goes up and back down) is passed sooner stopping: it stops there, no blend having collided.
// Followed by a gentle corner (on in about the same direction, the last wrist turning), the
// stretch blends sooner than it stops, at both.
TEST(BlendedPath, ACornerThatBlendsSlowerThanItStopsStops) {
  const Path sharp = {kLeft, {0.1096, -0.6225, 0.1185, 2.2066, -0.0554, -0.3814}, kRight};
  Path on = sharp;
  on.push_back({-0.98, 0.485, 1.536, -0.44, 1.861, 0.576});
  Functionalities f = loadAll(writeScene("blend_sharp.xml", {}));
  ASSERT_TRUE(f.ok());
  for (size_t i = 0; i + 1 < on.size(); ++i)
    ASSERT_TRUE(f.c->checkMotion(on[i], on[i + 1]).clear());
  JointTrajectory t;
  BlendReport report;
  ASSERT_TRUE(star::planning::timeJointPathAround(*f.k, *f.c, sharp, 0.01, t, report));
  EXPECT_EQ(report.stops, std::vector<size_t>{1});
  EXPECT_EQ(report.collidingBlends, 0u);
  EXPECT_DOUBLE_EQ(t.duration(), report.stoppingDuration_s);
  ASSERT_TRUE(star::planning::timeJointPathAround(*f.k, *f.c, on, 0.01, t, report));
  EXPECT_TRUE(report.stops.empty());
  EXPECT_LT(t.duration(), report.stoppingDuration_s);
  expectFromTo(t, on, f.k->limits());
  expectTightlyWithinLimits(t, *f.k);
  EXPECT_EQ(firstReferenceCollision(t, {}), "");
}

TEST(BlendedPath, TheSameRandomSeedGivesTheSameTiming) {
  const std::string scene = writeScene("blend_seed.xml", {kPost, kBeam});
  auto planned = [&] {
    Functionalities f = loadAll(scene, {{"RandomSeed", "7"}});
    JointTrajectory t;
    JointPath path;
    EXPECT_TRUE(f.ok());
    if (!f.ok()) return std::make_pair(t, path);
    const star::MotionPlanningResult r = star::planning::planJointMotionAround(
        *f.k, *f.c, *f.planner, kLeft, JointGoal::ofJoints(kRight), 0.01, t, path);
    EXPECT_TRUE(r.ok()) << r.message;
    return std::make_pair(t, path);
  };
  const auto [a, pathA] = planned();
  const auto [b, pathB] = planned();
  EXPECT_EQ(pathA.waypoints, pathB.waypoints);
  EXPECT_EQ(pathA.timing.stops, pathB.timing.stops);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {  // bit for bit
    EXPECT_EQ(a.points[i].time_from_start, b.points[i].time_from_start);
    EXPECT_EQ(a.points[i].positions, b.points[i].positions);
    EXPECT_EQ(a.points[i].velocities, b.points[i].velocities);
  }
}

// Stopped anywhere along a blended trajectory (its form is a line's: points with velocities,
// Hermite between them, not one joint-space segment), PathBrake keeps to its curve, within the
// limits, and comes to rest.
TEST(BlendedPath, PathBrakeStopsItAlongItsCurve) {
  auto k = load<star::ArmKinematicsInterface>("arm_prob3_kinematics");
  ASSERT_TRUE(k);
  std::vector<bool> stopAt;
  const JointTrajectory t =
      star::planning::timeBlendedPath(kOverThePost, stopAt, k->limits(), k->limitMargin(), 0.01);
  ASSERT_EQ(stopAt, (std::vector<bool>{true, false, false, true}));
  constexpr double kPeriod = 0.004, kScale = 0.999;
  const star::JointLimits& l = k->limits();
  star::trajectory::TrajectorySampler sampler;
  std::vector<double> q, qd, qdd, pq, pqd, pqdd;
  for (double from = 0.1; from < t.duration(); from += 0.37) {
    SCOPED_TRACE("braked at " + std::to_string(from));
    sampler.restart();
    sampler.sample(t, from, pq, pqd, pqdd);
    star::trajectory::PathBrake brake;
    ASSERT_TRUE(brake.plan(t, from, pqdd, l, kScale, kPeriod).ok());
    double tau = from;  // where on the trajectory the brake is: forward only
    star::trajectory::TrajectorySampler along;
    std::vector<double> tq, tqd;
    for (double at = kPeriod;; at += kPeriod) {
      brake.sample(t, std::min(at, brake.duration()), q, qd, qdd);
      for (size_t j = 0; j < q.size(); ++j) {
        EXPECT_LE(std::fabs(qd[j]), kScale * l.maxVelocity[j] * (1 + 1e-9));
        EXPECT_LE(std::fabs(qdd[j]), kScale * l.maxAcceleration[j] * (1 + 1e-9));
        EXPECT_LE(std::fabs(qdd[j] - pqdd[j]) / kPeriod, kScale * l.maxJerk[j] * (1 + 1e-6));
      }
      // On the curve: the trajectory passes within 0.2 mrad of each sample, at or after the last.
      double nearest = INFINITY, nearestAt = tau;
      along.restart();
      for (double s = tau; s <= std::min(t.duration(), tau + 0.05); s += 1e-4) {
        along.sample(t, s, tq, tqd);
        double d = 0;
        for (size_t j = 0; j < q.size(); ++j) d = std::max(d, std::fabs(tq[j] - q[j]));
        if (d < nearest) nearest = d, nearestAt = s;
      }
      ASSERT_LT(nearest, 2e-4) << "off the curve at brake time " << at;
      tau = nearestAt;
      pqdd = qdd;
      if (at >= brake.duration()) break;
    }
    for (double v : qd) EXPECT_EQ(v, 0.0);
  }
}

}  // namespace

namespace {

// Bad waypoints are refused, named, with nothing timed: none, a wrong count, NaN, a joint
// outside its limits.
TEST(BlendedPath, BadWaypointsAreANamedRefusal) {
  Functionalities f = loadAll(writeScene("blend_bad.xml", {}));
  ASSERT_TRUE(f.ok());
  std::vector<double> outside = kLeft;
  outside[1] = 3.0;
  for (const auto& [w, says] : std::vector<std::pair<Path, std::string>>{
           {{}, "no waypoints"},
           {{kLeft, {0.1, 0.2}}, "waypoint 2"},
           {{kLeft, {0, NAN, 1.3, 0, 1.5, 0}, kRight}, "waypoint 2"},
           {{kLeft, kRight, outside}, "waypoint 3"}}) {
    JointTrajectory t;
    BlendReport report;
    const star::Status st = star::planning::timeJointPathAround(*f.k, *f.c, w, 0.01, t, report);
    EXPECT_FALSE(st.ok());
    EXPECT_THAT(st.message(), ::testing::HasSubstr(says));
    EXPECT_TRUE(t.points.empty());
  }
}

}  // namespace
