// The line planner's bounds at their edges, on the KDL plugin: just inside is planned, just
// outside is refused; and what the planner promises the driver (every joint-space midpoint, which
// the driver passes through, within PathTolerance and RotationTolerance of the line; joint speeds
// and accelerations within LimitMargin of their limits) holds when a plan uses the tolerance up
// to its edge, not only with room to spare. scripts/mutation-test.sh removes and loosens each of
// these guards (`// guard: line-...` in LinePlanner.cpp) and requires a test here to fail.
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "KinematicsFixture.hpp"

namespace {

using star::KinematicsStatus;
using star::Transform3D;
using star::manipulation_msgs::JointTrajectory;
using ::testing::HasSubstr;
using Overrides = std::map<std::string, std::string>;

const std::vector<double> kReady = {0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0};
constexpr double kUpper6 = 2.95833;  // joint 6's upper limit in urdf/prob3.urdf

struct Planner {
  std::shared_ptr<star::ArmKinematicsInterface> k;
  JointTrajectory trajectory;

  explicit Planner(const Overrides& overrides = {}) {
    auto loaded = startest::loadKinematics(startest::kKdlPlugin, overrides);
    EXPECT_TRUE(loaded.status.ok()) << loaded.status.message();
    k = loaded.k;
  }
  Transform3D fk(const std::vector<double>& q) const {
    Transform3D pose;
    EXPECT_TRUE(k->computeDirectKinematics(q, pose).ok());
    return pose;
  }
  star::LinearTrajectoryResult line(const Transform3D& start, const Transform3D& goal,
                                    const std::vector<double>& from = kReady) {
    return k->computeLinearTrajectory(start, goal, trajectory, from);
  }
};

Eigen::Quaterniond quaternion(const Transform3D& p) {
  return Eigen::Quaterniond(
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p.rotation().data()));
}

Transform3D withRotation(const Transform3D::Vector& at, const Eigen::Quaterniond& q) {
  Transform3D::Matrix m;
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.data()) = q.toRotationMatrix();
  return Transform3D(at, m);
}

Transform3D shifted(const Transform3D& p, double dx, double dy, double dz) {
  const auto& at = p.position();
  return Transform3D({at[0] + dx, at[1] + dy, at[2] + dz}, p.rotation());
}

// Turned by `angle` about the tool's own axis `axis`.
Transform3D turned(const Transform3D& p, const Eigen::Vector3d& axis, double angle) {
  return withRotation(p.position(),
                      quaternion(p) * Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)));
}

// The pose halfway along a straight line between two poses: the positions' mean, the
// orientations' geodesic midpoint (the line turns about one axis at a rate proportional to its
// progress, so halfway between two of its points is this).
Transform3D halfway(const Transform3D& a, const Transform3D& b) {
  const auto& pa = a.position();
  const auto& pb = b.position();
  return withRotation({0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1]), 0.5 * (pa[2] + pb[2])},
                      quaternion(a).slerp(0.5, quaternion(b)));
}

struct MidpointDeviation {
  double metres = 0, radians = 0;
};

// Of the joint-space midpoints of consecutive points (where the driver's interpolation passes)
// from the line, the largest. With the planner's own figure for its waypoints' midpoints (the
// report), which is what its tolerance bounds: the points it adds between waypoints where the
// profile is slow lie closer together still.
MidpointDeviation worstMidpoint(const Planner& p) {
  MidpointDeviation worst;
  const auto& points = p.trajectory.points;
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    std::vector<double> mid(points[i].positions.size());
    for (size_t j = 0; j < mid.size(); ++j)
      mid[j] = 0.5 * (points[i].positions[j] + points[i + 1].positions[j]);
    const Transform3D onLine = halfway(p.fk(points[i].positions), p.fk(points[i + 1].positions));
    const Transform3D at = p.fk(mid);
    worst.metres = std::max(worst.metres, star::positionDistance(at, onLine));
    worst.radians = std::max(worst.radians, star::rotationDistance(at, onLine));
  }
  return worst;
}

// --- where a line may start -----------------------------------------------------------------

TEST(PlannerGuards, ALineStartsWithinPathToleranceOfTheArmNotBeyond) {
  Planner p;  // PathTolerance 1 mm
  const Transform3D here = p.fk(kReady);
  const Transform3D goal = shifted(here, 0, 0, -0.02);
  EXPECT_TRUE(p.line(shifted(here, 0.99e-3, 0, 0), goal).ok());
  const auto beyond = p.line(shifted(here, 1.01e-3, 0, 0), goal);
  EXPECT_EQ(beyond.code, KinematicsStatus::InvalidInput);
  EXPECT_THAT(beyond.message, HasSubstr("the line must start where the arm is"));
}

TEST(PlannerGuards, ALineStartsWithinRotationToleranceOfTheArmNotBeyond) {
  Planner p;  // RotationTolerance 0.01 rad
  const Transform3D here = p.fk(kReady);
  const Transform3D goal = shifted(here, 0, 0, -0.02);
  EXPECT_TRUE(p.line(turned(here, Eigen::Vector3d::UnitX(), 0.0099), goal).ok());
  const auto beyond = p.line(turned(here, Eigen::Vector3d::UnitX(), 0.0101), goal);
  EXPECT_EQ(beyond.code, KinematicsStatus::InvalidInput);
  EXPECT_THAT(beyond.message, HasSubstr("the line must start where the arm is"));
}

TEST(PlannerGuards, ALineStartsAtAJointLimitNotBeyond) {
  Planner p;
  std::vector<double> atLimit = kReady;
  atLimit[5] = kUpper6;
  const Transform3D here = p.fk(atLimit);
  const auto inside = p.line(here, shifted(here, 0, 0, -0.02), atLimit);
  EXPECT_TRUE(inside.ok()) << inside.message;
  std::vector<double> past = atLimit;
  past[5] = kUpper6 + 1e-6;
  const auto beyond = p.line(p.fk(past), shifted(p.fk(past), 0, 0, -0.02), past);
  EXPECT_EQ(beyond.code, KinematicsStatus::InvalidInput);
  EXPECT_THAT(beyond.message, HasSubstr("lastJointState"));
}

// --- what a planned line keeps to ------------------------------------------------------------

// Coarse steps (7 cm), so that the joint-space midpoints leave the line by about a millimetre:
// the planner must halve some steps until each midpoint is within PathTolerance (1 mm), and a
// tolerance twice as loose would halve none. A loose rotation tolerance, so that the position
// decides.
TEST(PlannerGuards, EveryMidpointIsWithinPathToleranceWhenTheToleranceIsUsedUp) {
  Planner p(Overrides{{"PathStep", "0.07"}, {"RotationTolerance", "0.5"}});
  const Transform3D here = p.fk(kReady);
  const Transform3D goal = shifted(here, -0.1, 0.25, 0.05);
  const auto r = p.line(here, goal);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LE(worstMidpoint(p).metres, 1e-3 + 1e-6);
  EXPECT_LE(r.report.maxPathDeviation_m, 1e-3 + 1e-6);
  // The coarse steps' midpoints are 1.7 mm off (a tolerance twice as loose takes them); halved,
  // a quarter of that.
  EXPECT_GT(r.report.maxPathDeviation_m, 0.3e-3) << "the line does not use its tolerance";
}

// The same for the orientation: a tilt of 0.6 rad in coarse steps of 0.3 rad, a loose path
// tolerance (5 mm) and a tight rotation tolerance (5 mrad), so that the rotation decides.
TEST(PlannerGuards, EveryMidpointIsWithinRotationToleranceWhenTheToleranceIsUsedUp) {
  Planner p(Overrides{{"PathStep", "0.05"},
                      {"RotationStep", "0.3"},
                      {"PathTolerance", "0.005"},
                      {"RotationTolerance", "0.005"}});
  const Transform3D here = p.fk(kReady);
  const auto r = p.line(here, turned(shifted(here, 0, 0.1, 0), Eigen::Vector3d::UnitX(), 0.6));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LE(worstMidpoint(p).radians, 0.005 + 1e-6);
  EXPECT_LE(r.report.maxRotationDeviation_rad, 0.005 + 1e-6);
  EXPECT_GT(r.report.maxRotationDeviation_rad, 0.0025) << "the line does not use its tolerance";
}

// A tool speed and acceleration the joints cannot keep up with: the planner slows the line until
// the fastest joint is at LimitMargin of its velocity or acceleration limit, and no faster (finite
// differences of the planned points, at rest at both ends).
TEST(PlannerGuards, JointSpeedsAreWithinLimitMarginWhenTheTimingUsesItUp) {
  Planner p(Overrides{{"MaxToolSpeed", "0.4"}, {"MaxToolAcceleration", "1"}});
  const Transform3D here = p.fk(kReady);
  const auto r = p.line(here, shifted(here, 0, 0.3, 0));
  ASSERT_TRUE(r.ok()) << r.message;
  // Slowed, but by less than half: a timing twice as loose would have taken it unslowed.
  EXPECT_LT(r.report.timeScale, 1.0) << "the joints did not limit the line: not a test of it";
  EXPECT_GT(r.report.timeScale, 0.5);
  const star::JointLimits& lim = p.k->limits();
  const double margin = p.k->limitMargin();
  const auto& pts = p.trajectory.points;
  const size_t n = lim.maxVelocity.size();
  std::vector<double> before(n, 0.0);  // the previous segment's velocity
  double worst = 0;
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const double dt = pts[i + 1].time_from_start - pts[i].time_from_start;
    const double span =
        i == 0 ? dt : 0.5 * (pts[i + 1].time_from_start - pts[i - 1].time_from_start);
    for (size_t j = 0; j < n; ++j) {
      const double v = (pts[i + 1].positions[j] - pts[i].positions[j]) / dt;
      double a = std::fabs(v - before[j]) / span;
      if (i + 2 == pts.size()) a = std::max(a, std::fabs(v) / dt);  // and stops
      worst = std::max({worst, std::fabs(v) / (margin * lim.maxVelocity[j]),
                        std::sqrt(a / (margin * lim.maxAcceleration[j]))});
      before[j] = v;
    }
  }
  EXPECT_LE(worst, 1.0 + 1e-9);
  EXPECT_GT(worst, 0.98) << "the timing leaves room: the line could be faster";
}

}  // namespace
