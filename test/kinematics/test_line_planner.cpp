// The LinePlanner's rules on solvers whose answers are known in closed form: a gantry (three
// sliding joints, q = the tool's position) and a gantry whose first joint is folded (x = q1^2,
// two branches), so that every waypoint, midpoint and time can be checked exactly.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>

#include <kdl/path_line.hpp>
#include <kdl/rotational_interpolation_sa.hpp>

#include "star/kdl_chain/KdlFrames.hpp"
#include "star/planning/LinePlanner.hpp"
#include "star/trajectory/RestToRestProfile.hpp"

namespace {

using star::KinematicsResult;
using star::KinematicsStatus;
using star::Transform3D;
using ::testing::HasSubstr;

class Gantry : public star::planning::ChainSolver {
 public:
  void fk(const double* q, Transform3D& pose) override {
    pose = Transform3D({folded ? q[0] * q[0] : q[0], q[1], q[2]}, Transform3D().rotation());
  }
  KinematicsResult ik(const Transform3D& pose, const double* seed, double* q, bool) override {
    ++calls;
    const auto& p = pose.position();
    if (failBeyondX && p[0] > *failBeyondX)
      return KinematicsResult::failure(KinematicsStatus::NoSolutionWithinLimits, "beyond x");
    // Folded: the branch nearest the seed, or, with flipAtX, the negative branch from there on
    // whatever the seed says (a solver that switches branches silently).
    const double root = folded ? std::sqrt(std::max(0.0, p[0])) : p[0];
    const bool negative = flipAtX ? p[0] > *flipAtX : seed[0] < 0;
    q[0] = folded && negative ? -root : root;
    q[1] = p[1];
    q[2] = p[2];
    return KinematicsResult::success();
  }
  bool exact() const override { return exactAnswers; }

  bool folded = false, exactAnswers = false;
  std::optional<double> failBeyondX, flipAtX;
  int calls = 0;
};

star::JointLimits gantryLimits(double velocity, double acceleration) {
  star::JointLimits l;
  l.lower.assign(3, -10);
  l.upper.assign(3, 10);
  l.maxVelocity.assign(3, velocity);
  l.maxAcceleration.assign(3, acceleration);
  return l;
}

struct Planned {
  star::LinearTrajectoryResult result;
  star::manipulation_msgs::JointTrajectory trajectory;
};

Planned plan(Gantry& g, const star::JointLimits& limits, const std::vector<double>& from,
             const Transform3D& to, star::planning::LinePlannerSettings settings = {}) {
  star::planning::LinePlanner planner(g, limits, {"x", "y", "z"});
  planner.setSettings(settings);
  Transform3D start;
  g.fk(from.data(), start);
  Planned p;
  p.result = planner.plan(start, to, p.trajectory, from);
  return p;
}

const Transform3D kGoal({0.3, 0.1, 0.0}, Transform3D().rotation());

// Both ways a solver can be: checked at every point, or exact (points taken as on the path).
class LinePlannerOnAGantry : public ::testing::TestWithParam<bool> {};

// Timed by the jerk-limited profile along the path (MaxToolJerk), or by the trapezoid with
// MaxToolJerk 0.
TEST_P(LinePlannerOnAGantry, SolvesEveryWaypointOnceAndTimesThemByThePathProfile) {
  for (const double jerk : {star::planning::LinePlannerSettings{}.maxToolJerk, 0.0}) {
    SCOPED_TRACE(jerk > 0 ? "jerk-limited" : "trapezoid");
    Gantry g;
    g.exactAnswers = GetParam();
    star::planning::LinePlannerSettings s;  // 1 mm steps, 0.25 m/s, 0.5 m/s^2, 5 m/s^3
    s.maxToolJerk = jerk;
    const Planned p = plan(g, gantryLimits(100, 100), {0, 0, 0}, kGoal, s);
    ASSERT_TRUE(p.result.ok()) << p.result.message;
    const double length = std::hypot(0.3, 0.1);
    const size_t segments = static_cast<size_t>(std::ceil(length / s.pathStep - 1e-9));
    // The waypoints, and where the profile is slow (near the ends) points between them.
    ASSERT_GT(p.trajectory.points.size(), segments + 1);
    EXPECT_EQ(g.calls, static_cast<int>(segments));  // no subdivision, no restart
    EXPECT_EQ(p.result.report.waypoints, segments + 1);
    EXPECT_EQ(p.result.report.restarts, 0);
    EXPECT_EQ(p.result.report.timeScale, 1.0);  // the joints are never the limit here
    const star::trajectory::RestToRestProfile profile(
        length, {s.maxToolSpeed, s.maxToolAcceleration, jerk > 0 ? jerk : INFINITY});
    EXPECT_EQ(profile.jerkLimited(), jerk > 0);
    EXPECT_NEAR(p.result.report.duration_s, profile.duration(), 1e-12);
    double lastTime = -1;
    for (size_t i = 0; i < p.trajectory.points.size(); ++i) {
      const auto& point = p.trajectory.points[i];
      const double along = std::hypot(point.positions[0], point.positions[1]);
      ASSERT_NEAR(point.positions[1], point.positions[0] / 3, 1e-12) << i;  // on the line
      ASSERT_NEAR(point.time_from_start, profile.timeAt(along), 1e-9) << i;
      ASSERT_GT(point.time_from_start, lastTime) << i;
      if (i > 0) {
        ASSERT_LE(point.time_from_start - lastTime, 0.0101) << i;  // close in time
      }
      lastTime = point.time_from_start;
      // The velocity is the path's direction times the profile's speed (zero at both ends),
      // up to the spline's rounding of the profile.
      const double speed = profile.speed(point.time_from_start);
      ASSERT_NEAR(point.velocities[0], 0.3 / length * speed, 1e-3 * s.maxToolSpeed) << i;
    }
    EXPECT_EQ(p.trajectory.points.front().velocities[0], 0.0);
    EXPECT_EQ(p.trajectory.points.back().velocities[0], 0.0);
    EXPECT_LT(p.result.report.maxPathDeviation_m, 1e-12);
  }
}

TEST_P(LinePlannerOnAGantry, SlowsTheLineUntilEveryJointIsWithinWhatItMayUse) {
  Gantry g;
  g.exactAnswers = GetParam();
  star::planning::LinePlannerSettings s;
  const star::JointLimits limits = gantryLimits(0.05, 0.05);  // far below the tool's 0.25 m/s
  const Planned p = plan(g, limits, {0, 0, 0}, kGoal, s);
  ASSERT_TRUE(p.result.ok()) << p.result.message;
  EXPECT_LT(p.result.report.timeScale, 1.0);
  const auto& pts = p.trajectory.points;
  double fastest = 0;
  for (size_t i = 1; i < pts.size(); ++i) {
    const double dt = pts[i].time_from_start - pts[i - 1].time_from_start;
    ASSERT_GT(dt, 0) << i;
    for (size_t j = 0; j < 3; ++j) {
      const double v = std::fabs(pts[i].positions[j] - pts[i - 1].positions[j]) / dt;
      ASSERT_LE(v, s.limitMargin * limits.maxVelocity[j] * (1 + 1e-9)) << i;
      fastest = std::max(fastest, v / (s.limitMargin * limits.maxVelocity[j]));
    }
  }
  EXPECT_GT(fastest, 0.95);  // slowed as much as needed, not more
}

INSTANTIATE_TEST_SUITE_P(Solvers, LinePlannerOnAGantry, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Exact" : "Checked"; });

// A free body: q = the tool's position and its rotation vector (axis times angle), exact both
// ways, so that a line that turns can be checked against Path_Line point by point.
class FreeBody : public star::planning::ChainSolver {
 public:
  void fk(const double* q, Transform3D& pose) override {
    const KDL::Vector turn(q[3], q[4], q[5]);
    const double angle = turn.Norm();
    const KDL::Rotation r = angle > 0 ? KDL::Rotation::Rot(turn, angle) : KDL::Rotation();
    pose = star::kinematics::fromKdl(KDL::Frame(r, KDL::Vector(q[0], q[1], q[2])));
  }
  KinematicsResult ik(const Transform3D& pose, const double*, double* q, bool) override {
    const KDL::Frame f = star::kinematics::toKdl(pose);
    const KDL::Vector turn = f.M.GetRot();
    for (int i = 0; i < 3; ++i) q[i] = f.p(i), q[3 + i] = turn(i);
    return KinematicsResult::success();
  }
  bool exact() const override { return exactAnswers; }
  bool exactAnswers = false;
};

// The points between the planner's Path_Line anchors are stepped on in closed form and each
// midpoint's pose is taken in closed form: both must be Path_Line's own poses up to rounding.
TEST_P(LinePlannerOnAGantry, EveryPointOfATurningLineIsPathLinesPose) {
  FreeBody body;
  body.exactAnswers = GetParam();
  star::JointLimits limits;
  limits.lower.assign(6, -10);
  limits.upper.assign(6, 10);
  limits.maxVelocity.assign(6, 100);
  limits.maxAcceleration.assign(6, 100);
  const std::vector<double> from = {0.1, -0.2, 0.3, 0.2, -0.1, 0.3};
  Transform3D start;
  body.fk(from.data(), start);
  const Transform3D goal = Transform3D::fromXYZRPY(0.4, 0.1, 0.2, 0.9, -0.4, 1.2);
  const star::planning::LinePlannerSettings s;
  star::planning::LinePlanner planner(body, limits, {"x", "y", "z", "rx", "ry", "rz"});
  star::manipulation_msgs::JointTrajectory trajectory;
  const auto result = planner.plan(start, goal, trajectory, from);
  ASSERT_TRUE(result.ok()) << result.message;
  const size_t segments = result.report.waypoints - 1;
  ASSERT_GT(segments, 100u);  // many points between two anchors
  KDL::Path_Line path(star::kinematics::toKdl(start), star::kinematics::toKdl(goal),
                      new KDL::RotationalInterpolation_SingleAxis(), s.eqRadius, true);
  // Where along the path a point is, from its position (the position moves evenly with the
  // path parameter); the waypoints are at whole steps, the points added where the profile is
  // slow lie between them on the waypoints' parabola in joint space (about 1e-9 off here).
  const double step = path.PathLength() / double(segments);
  const Transform3D goalPose = star::kinematics::fromKdl(path.Pos(path.PathLength()));
  size_t waypoints = 0;
  for (const auto& point : trajectory.points) {
    Transform3D planned;
    body.fk(point.positions.data(), planned);
    const double along = path.PathLength() * star::positionDistance(planned, start) /
                         star::positionDistance(goalPose, start);
    const bool waypoint = std::fabs(along / step - std::round(along / step)) < 1e-6;
    const double at = waypoint ? step * std::round(along / step) : along;
    const Transform3D onPath = star::kinematics::fromKdl(path.Pos(at));
    const double tolerance = waypoint ? 1e-12 : 1e-8;
    waypoints += waypoint;
    ASSERT_LT(star::positionDistance(planned, onPath), tolerance) << along;
    ASSERT_LT(star::rotationDistance(planned, onPath), tolerance) << along;
  }
  EXPECT_EQ(waypoints, segments + 1);
  // A joint-space midpoint of two rotation vectors leaves the single-axis turn by second order
  // in the step (about 4e-8 rad here); a midpoint pose off the path would be off by about half
  // a step (1e-3 rad).
  EXPECT_LT(result.report.maxRotationDeviation_rad, 1e-6);
  EXPECT_LT(result.report.maxPathDeviation_m, 1e-12);
}

TEST(LinePlanner, AFailingWaypointIsNamedAndNothingIsPlanned) {
  Gantry g;
  g.failBeyondX = 0.15;
  star::planning::LinePlannerSettings s;
  s.maxRestarts = 2;
  const Planned p = plan(g, gantryLimits(100, 100), {0, 0, 0}, kGoal, s);
  ASSERT_FALSE(p.result.ok());
  EXPECT_EQ(p.result.code, KinematicsStatus::NoSolutionWithinLimits);
  EXPECT_THAT(p.result.message, HasSubstr("beyond x"));
  EXPECT_THAT(p.result.message, HasSubstr("2 restarts"));
  // x passes 0.15 at half the line: waypoint 160 of 318 is the first beyond it.
  EXPECT_THAT(p.result.message, HasSubstr("waypoint 160 of 318"));
  EXPECT_EQ(p.result.report.failedWaypoint, 160u);
  EXPECT_NEAR(p.result.report.completedFraction, 0.5, 0.01);
  EXPECT_TRUE(p.trajectory.points.empty());
}

TEST(LinePlanner, ASolverThatSwitchesBranchesIsADiscontinuity) {
  Gantry g;
  g.folded = true;
  g.flipAtX = 0.05;
  const Transform3D goal({0.09, 0, 0}, Transform3D().rotation());
  const Planned p = plan(g, gantryLimits(100, 100), {0.1, 0, 0}, goal);  // x = 0.01
  ASSERT_FALSE(p.result.ok());
  EXPECT_EQ(p.result.code, KinematicsStatus::Discontinuity);
  EXPECT_THAT(p.result.message, HasSubstr("discontinuity between waypoints"));
  EXPECT_THAT(p.result.message, HasSubstr("off the line"));
  EXPECT_TRUE(p.trajectory.points.empty());
  // On the seed's branch all the way, the same line is fine.
  g.flipAtX.reset();
  const Planned q = plan(g, gantryLimits(100, 100), {0.1, 0, 0}, goal);
  ASSERT_TRUE(q.result.ok()) << q.result.message;
  EXPECT_NEAR(q.trajectory.points.back().positions[0], 0.3, 1e-12);
}

TEST(LinePlanner, TheStartMustBeWhereTheArmIs) {
  Gantry g;
  star::planning::LinePlanner planner(g, gantryLimits(1, 1), {"x", "y", "z"});
  star::manipulation_msgs::JointTrajectory t;
  const auto r =
      planner.plan(Transform3D({0.1, 0, 0}, Transform3D().rotation()), kGoal, t, {0, 0, 0});
  EXPECT_EQ(r.code, KinematicsStatus::InvalidInput);
  EXPECT_THAT(r.message, HasSubstr("the line must start where the arm is"));
  EXPECT_EQ(g.calls, 0);
}

}  // namespace
