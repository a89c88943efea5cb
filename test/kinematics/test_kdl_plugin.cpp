// The KDL kinematics plugin against an independent reference written from docs/prob3.md.
#include <cstdlib>
#include <fstream>

#include "LineChecks.hpp"

namespace {

using namespace startest;

const char* kPlugin = kKdlPlugin;

using KdlPlugin = KinematicsPluginTest;

TEST(Prob3Urdf, CheckUrdfAcceptsIt) {
  const std::string cmd = "check_urdf " STAR_SOURCE_DIR "/urdf/prob3.urdf > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}

TEST_P(EachKinematicsPlugin, ZeroPoseAndLimitsMatchProb3) {
  Transform3D pose;
  ASSERT_TRUE(k->computeDirectKinematics(std::vector<double>(6, 0.0), pose).ok());
  EXPECT_NEAR(pose.position()[0], 0, 1e-12);
  EXPECT_NEAR(pose.position()[1], 0, 1e-12);
  EXPECT_NEAR(pose.position()[2], 1.3785, 1e-12);
  EXPECT_NEAR(star::rotationDistance(pose, Transform3D()), 0, 1e-12);
  const star::JointLimits& lim = k->limits();
  ASSERT_EQ(k->jointCount(), 6u);
  EXPECT_EQ(k->jointNames()[0], "prob3_joint1");
  EXPECT_EQ(k->jointNames()[5], "prob3_joint6");
  for (size_t j = 0; j < 6; ++j) {
    EXPECT_DOUBLE_EQ(lim.lower[j], prob3ref::kLower[j]);
    EXPECT_DOUBLE_EQ(lim.upper[j], prob3ref::kUpper[j]);
    EXPECT_DOUBLE_EQ(lim.maxVelocity[j], prob3ref::kMaxVelocity[j]);
    EXPECT_DOUBLE_EQ(lim.maxAcceleration[j], prob3ref::kMaxAcceleration[j]);
  }
}

TEST_P(EachKinematicsPlugin, ForwardKinematicsAgreesWithIndependentReference) {
  std::mt19937 rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Q q = prob3ref::randomWithinLimits(rng);
    Transform3D pose;
    ASSERT_TRUE(k->computeDirectKinematics(vec(q), pose).ok());
    const Eigen::Isometry3d ref = prob3ref::fk(q);
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(pose.position()[size_t(a)], ref.translation()[a], 1e-9) << i;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(pose.r(r, c), ref.linear()(r, c), 1e-9) << i;
  }
}

TEST(Transform3D, RpyIsFixedAxesXThenYThenZ) {
  const Transform3D t = Transform3D::fromXYZRPY(1, 2, 3, 0.3, -0.4, 1.1);
  const Eigen::Matrix3d ref = prob3ref::rpy(0.3, -0.4, 1.1);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(t.r(r, c), ref(r, c), 1e-15);
  const auto a = t.rpy();
  EXPECT_NEAR(a[0], 0.3, 1e-12);
  EXPECT_NEAR(a[1], -0.4, 1e-12);
  EXPECT_NEAR(a[2], 1.1, 1e-12);
  const Transform3D u = t * t.inverse();
  EXPECT_NEAR(star::positionDistance(u, Transform3D()), 0, 1e-12);
  EXPECT_NEAR(star::rotationDistance(u, Transform3D()), 0, 1e-12);
  EXPECT_NEAR(star::rotationDistance(Transform3D(), Transform3D::fromXYZRPY(0, 0, 0, 0, 0, 1e-7)),
              1e-7, 1e-15);
  EXPECT_NEAR(star::rotationDistance(Transform3D(), Transform3D::fromXYZRPY(0, 0, 0, M_PI, 0, 0)),
              M_PI, 1e-12);
}

TEST(ReferenceModel, ClosedFormIkInvertsReferenceFk) {
  // The test oracle itself must be right before it judges the plugin.
  std::mt19937 rng(2);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const Q q = prob3ref::randomWithinLimits(rng, 0.1);
    if (std::fabs(std::sin(q[4])) < 0.05 || std::fabs(std::sin(q[2])) < 0.05) continue;
    auto sol = prob3ref::ik(prob3ref::fk(q), prob3ref::branchOf(q));
    ASSERT_TRUE(sol.has_value());
    for (size_t j = 0; j < 6; ++j) EXPECT_NEAR((*sol)[j], q[j], 1e-9) << i << " joint " << j;
    ++checked;
  }
  EXPECT_GT(checked, 1500);
}

// Round trips on random in-limit configurations; returns the success rate. Every answer
// called a success must be within limits and match the pose.
double roundTripSuccessRate(star::ArmKinematicsInterface& k, bool seededNearTruth, int trials) {
  std::mt19937 rng(3);
  int ok = 0;
  std::vector<double> answer;
  for (int i = 0; i < trials; ++i) {
    const Q q = prob3ref::randomWithinLimits(rng);
    const Eigen::Isometry3d ref = prob3ref::fk(q);
    const Transform3D pose = star::fromEigen(ref);
    std::vector<double> seed = vec(q);
    for (size_t j = 0; j < 6; ++j)
      seed[j] = std::clamp(seed[j] + std::uniform_real_distribution<double>(-0.05, 0.05)(rng),
                           prob3ref::kLower[j], prob3ref::kUpper[j]);
    const star::KinematicsResult r = seededNearTruth
                                         ? k.computeInverseKinematics(pose, answer, seed)
                                         : k.computeInverseKinematics(pose, answer);
    if (!r.ok()) continue;
    ++ok;
    EXPECT_TRUE(prob3ref::withinLimits(arr(answer), -1e-12)) << i;
    const Eigen::Isometry3d got = prob3ref::fk(arr(answer));
    EXPECT_LT((got.translation() - ref.translation()).norm(), 1e-5) << i;
    EXPECT_LT(rotationAngle(got.linear(), ref.linear()), 1e-5) << i;
  }
  return double(ok) / trials;
}

TEST_F(KdlPlugin, InverseKinematicsRoundTripSeededNearTheTruth) {
  const double rate = roundTripSuccessRate(*k, true, 10000);
  RecordProperty("success_rate", std::to_string(rate));
  std::cout << "[ measured ] NR_JL seeded within 0.05 rad of the truth: " << 100 * rate
            << "% success on 10000 random in-limit configurations\n";
  EXPECT_GE(rate, 0.995);
}

// The baseline other plugins must beat (NR_JL from the upright arm often ends in a joint
// limit): docs/kinematics.md gives 36.6 % on 10,000 configurations. 2,000 of the same
// deterministic sequence keep the test short; the floor catches a solver that got worse.
TEST_F(KdlPlugin, InverseKinematicsRoundTripFromZeroSeedKeepsItsDocumentedRate) {
  const double rate = roundTripSuccessRate(*k, false, 2000);
  RecordProperty("success_rate", std::to_string(rate));
  std::cout << "[ measured ] NR_JL from the zero seed: " << 100 * rate
            << "% success on 2000 random in-limit configurations\n";
  EXPECT_GE(rate, 0.33);
}

// Random lines that the closed-form oracle finds feasible on the start's branch: lines a correct
// planner must always manage.
struct Line {
  Q start;
  Eigen::Isometry3d goal;
};

std::vector<Line> randomFeasibleLines(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Line> lines;
  while (int(lines.size()) < count) {
    const Q q0 = prob3ref::randomWithinLimits(rng, 0.2);
    if (std::fabs(q0[4]) < 0.3 || std::fabs(q0[2]) < 0.3) continue;
    const Eigen::Isometry3d a = prob3ref::fk(q0);
    Eigen::Vector3d d(u(rng), u(rng), u(rng));
    if (d.norm() < 1e-3) continue;
    d = d.normalized() * std::uniform_real_distribution<double>(0.02, 0.25)(rng);
    Eigen::Vector3d axis(u(rng), u(rng), u(rng));
    Eigen::Isometry3d goal = a;
    goal.translation() += d;
    goal.linear() =
        a.linear() *
        Eigen::AngleAxisd(std::uniform_real_distribution<double>(0, 0.5)(rng), axis.normalized())
            .toRotationMatrix();
    if (prob3ref::lineFeasibleOnBranch(q0, goal, 0.05, 0.15, 0.08)) lines.push_back({q0, goal});
  }
  return lines;
}

TEST_P(EachKinematicsPlugin, RandomFeasibleLinesAllSucceedOnTheLine) {
  const auto lines = randomFeasibleLines(200, 4);
  int restarts = 0;
  double worstDeviation = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    const auto& l = lines[i];
    star::manipulation_msgs::JointTrajectory traj;
    Transform3D start;
    ASSERT_TRUE(k->computeDirectKinematics(vec(l.start), start).ok());
    const auto r = k->computeLinearTrajectory(start, star::fromEigen(l.goal), traj, vec(l.start));
    ASSERT_TRUE(r.ok()) << "line " << i << ": " << r.message;
    restarts += r.report.restarts;
    worstDeviation = std::max(worstDeviation, r.report.maxPathDeviation_m);
    EXPECT_LE(r.report.timeScale, 1.0);
    EXPECT_NEAR(r.report.duration_s, traj.duration(), 1e-12);
    expectGoodLine(traj, l.start, l.goal, limitMargin(*k), "line " + std::to_string(i));
  }
  std::cout << "[ measured ] 200 lines: " << restarts << " restarts in all, worst deviation "
            << worstDeviation * 1000 << " mm\n";
}

struct LineCase {
  Q q0 = {0.2, 0.3, 1.3, 0.1, 1.4, -1.5};
  star::manipulation_msgs::JointTrajectory traj;
};

TEST_P(EachKinematicsPlugin, ZeroLengthLineIsOnePoint) {
  LineCase c;
  Transform3D here;
  ASSERT_TRUE(k->computeDirectKinematics(vec(c.q0), here).ok());
  const auto r = k->computeLinearTrajectory(here, here, c.traj, vec(c.q0));
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(c.traj.points.size(), 1u);
  EXPECT_EQ(c.traj.points[0].positions, vec(c.q0));
  EXPECT_EQ(c.traj.joint_names, k->jointNames());
}

TEST_P(EachKinematicsPlugin, PureRotationAndHalfTurnWork) {
  LineCase c;
  const Eigen::Isometry3d a = prob3ref::fk(c.q0);
  for (double angle : {0.4, M_PI}) {  // about the tool axis: q6 goes from -1.5 to -1.1 / 1.64
    Eigen::Isometry3d goal = a;
    goal.linear() = a.linear() * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ());
    const auto r =
        k->computeLinearTrajectory(star::fromEigen(a), star::fromEigen(goal), c.traj, vec(c.q0));
    ASSERT_TRUE(r.ok()) << angle << ": " << r.message;
    expectGoodLine(c.traj, c.q0, goal, limitMargin(*k), "rotation " + std::to_string(angle));
    EXPECT_GE(c.traj.points.size(), size_t(angle / 0.01));
  }
}

TEST_P(EachKinematicsPlugin, BadInputsAreClearErrors) {
  LineCase c;
  Transform3D here;
  ASSERT_TRUE(k->computeDirectKinematics(vec(c.q0), here).ok());
  const Transform3D nanPose = Transform3D::fromXYZRPY(NAN, 0, 0, 0, 0, 0);
  const Transform3D infPose = Transform3D::fromXYZRPY(0, 0, INFINITY, 0, 0, 0);
  auto line = [&](const Transform3D& s, const Transform3D& e, const std::vector<double>& q) {
    return k->computeLinearTrajectory(s, e, c.traj, q);
  };
  struct Case {
    star::LinearTrajectoryResult r;
    const char* expected;
  };
  std::vector<double> outside = vec(c.q0);
  outside[1] = 2.5;
  std::vector<double> nanQ = vec(c.q0);
  nanQ[3] = NAN;
  for (const Case& x :
       {Case{line(here, nanPose, vec(c.q0)), "goal pose is not finite"},
        Case{line(infPose, here, vec(c.q0)), "start pose is not finite"},
        Case{line(here, here, {0, 0, 0}), "lastJointState: 3 joint values for a 6-joint arm"},
        Case{line(here, here, nanQ), "lastJointState: joint 4 is not finite (nan)"},
        Case{line(here, here, outside), "joint 2 = 2.5 rad is outside"},
        Case{line(Transform3D(), here, vec(c.q0)), "start pose is"},
        // finite but absurd: once a one-point "success" (found by fuzzing)
        Case{line(here, Transform3D::fromXYZRPY(0.4, 0.1, -3.17e297, 0, 0, 0), vec(c.q0)),
             "no arm reaches that far"}}) {
    EXPECT_EQ(x.r.code, KinematicsStatus::InvalidInput) << x.expected;
    EXPECT_THAT(x.r.message, HasSubstr(x.expected));
    EXPECT_TRUE(c.traj.points.empty());
  }
  std::vector<double> q;
  auto fk = k->computeDirectKinematics({1, 2}, here);
  EXPECT_EQ(fk.code, KinematicsStatus::InvalidInput);
  auto ik = k->computeInverseKinematics(nanPose, q);
  EXPECT_EQ(ik.code, KinematicsStatus::InvalidInput);
  ik = k->computeInverseKinematics(here, q, {0, 0});
  EXPECT_EQ(ik.code, KinematicsStatus::InvalidInput);
  EXPECT_THAT(ik.message, HasSubstr("seed"));
}

TEST_F(KdlPlugin, UnreachableGoalFailsWithinTheIterationBoundAndSaysWhere) {
  LineCase c;
  Transform3D here;
  ASSERT_TRUE(k->computeDirectKinematics(vec(c.q0), here).ok());
  const Transform3D far = Transform3D::fromXYZRPY(1.5, 0.0, 0.5, 0, M_PI, 0);  // beyond reach
  const auto r = k->computeLinearTrajectory(here, far, c.traj, vec(c.q0));
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(r.code == KinematicsStatus::DidNotConverge ||
              r.code == KinematicsStatus::Discontinuity)
      << star::toString(r.code);
  EXPECT_THAT(r.message, HasSubstr("waypoint"));
  EXPECT_THAT(r.message, HasSubstr("restarts"));
  EXPECT_GT(r.report.completedFraction, 0.0);
  EXPECT_LT(r.report.completedFraction, 1.0);
  EXPECT_GT(r.report.failedWaypoint, 1u);
  EXPECT_TRUE(c.traj.points.empty());  // nothing to send
  std::vector<double> q;
  const auto ik = k->computeInverseKinematics(far, q);
  EXPECT_EQ(ik.code, KinematicsStatus::DidNotConverge);
  EXPECT_THAT(ik.message, HasSubstr("1000 iterations"));
}

// NR_JL seeded exactly at a singular configuration may not find the first waypoint: the
// pseudo-inverse has no step along the lost direction. A perturbed seed does. The two starts
// were found by a search over singular starts (q5 = 0: wrist; q3 = 0: elbow stretched) and
// short translations; the result is checked against the independent reference.
TEST(KdlPluginRestarts, ALineFromASingularStartNeedsARestartAndStaysOnTheLine) {
  struct SingularStart {
    const char* what;
    Q q0;
    Eigen::Vector3d move;
  };
  const SingularStart cases[] = {
      {"wrist singular (q5 = 0)",
       {-0.68265082094685958, -0.54486645397892541, -1.2261298180217257, -2.3584261029865097, 0,
        0.67274477198234184},
       {-0.020155, -0.013640, 0.040696}},
      {"elbow stretched (q3 = 0)",
       {-2.4648240677342574, 0.18057799022590748, 0, -1.2826185044732576, 1.6820376020353991,
        -0.39439175594105436},
       {0.019246, 0.031876, -0.005326}},
  };
  auto noRestarts = loadKinematics(kPlugin, {{"MaxRestarts", "0"}});
  auto withRestarts = loadKinematics(kPlugin);  // the shipped cfg: MaxRestarts 10
  ASSERT_TRUE(noRestarts.status.ok()) << noRestarts.status.message();
  ASSERT_TRUE(withRestarts.status.ok()) << withRestarts.status.message();
  for (const SingularStart& c : cases) {
    const Eigen::Isometry3d a = prob3ref::fk(c.q0);
    Eigen::Isometry3d goal = a;
    goal.translation() += c.move;
    star::manipulation_msgs::JointTrajectory traj;
    const auto first = noRestarts.k->computeLinearTrajectory(
        star::fromEigen(a), star::fromEigen(goal), traj, vec(c.q0));
    ASSERT_FALSE(first.ok()) << c.what << ": the start no longer needs a restart";
    EXPECT_EQ(first.code, KinematicsStatus::DidNotConverge) << c.what << ": " << first.message;
    EXPECT_THAT(first.message, HasSubstr("waypoint 2 of"));
    EXPECT_THAT(first.message, HasSubstr("0 restarts"));
    EXPECT_TRUE(traj.points.empty());

    const auto r = withRestarts.k->computeLinearTrajectory(star::fromEigen(a),
                                                           star::fromEigen(goal), traj, vec(c.q0));
    ASSERT_TRUE(r.ok()) << c.what << ": " << r.message;
    EXPECT_GE(r.report.restarts, 1) << c.what;
    std::cout << "[ measured ] " << c.what << ": " << r.report.restarts << " restarts\n";
    expectGoodLine(traj, c.q0, goal, limitMargin(*withRestarts.k), c.what);
  }
}

TEST(KdlPluginSetup, BadUrdfAndChainAreRefused) {
  const std::string bad = ::testing::TempDir() + "/broken.urdf";
  std::ofstream(bad) << "<robot name=\"x\"><link name=\"a\"/><joint name=\"j\"";
  auto broken = loadKinematics(kPlugin, {{"Urdf", bad}});
  ASSERT_FALSE(broken.status.ok());
  EXPECT_THAT(broken.status.message(), HasSubstr(bad));
  auto missing = loadKinematics(kPlugin, {{"Urdf", "no_such.urdf"}});
  ASSERT_FALSE(missing.status.ok());
  EXPECT_THAT(missing.status.message(), HasSubstr("no_such.urdf"));
  auto chain = loadKinematics(kPlugin, {{"TipLink", "hand"}});
  ASSERT_FALSE(chain.status.ok());
  EXPECT_THAT(chain.status.message(), HasSubstr("there is no link 'hand' (property TipLink"));
  auto acc = loadKinematics(kPlugin, {{"JointAccelerationLimits", "1 2 3"}});
  ASSERT_FALSE(acc.status.ok());
  EXPECT_THAT(acc.status.message(), HasSubstr("JointAccelerationLimits has 3 values"));
  auto jerk = loadKinematics(kPlugin, {{"JointJerkLimits", "1 2 3"}});
  ASSERT_FALSE(jerk.status.ok());
  EXPECT_THAT(jerk.status.message(), HasSubstr("JointJerkLimits has 3 values"));
  auto zero = loadKinematics(kPlugin, {{"JointJerkLimits", "1 2 3 0 5 6"}});
  ASSERT_FALSE(zero.status.ok());
  EXPECT_THAT(zero.status.message(), HasSubstr("JointJerkLimits"));
  EXPECT_THAT(zero.status.message(), HasSubstr("value 4 (0) must be finite and > 0"));
}

// prob3.urdf with one thing made unusable. A missing or zero axis passes urdfdom and kdl_parser
// but makes FK NaN (found by fuzzing): the plugins refuse it naming the joint.
TEST(KinematicsPluginSetup, UrdfsThatWouldGiveNaNAreRefusedNamingTheJoint) {
  std::ifstream in(STAR_SOURCE_DIR "/urdf/prob3.urdf");
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  struct Case {
    const char *from, *to, *expected;
  };
  int n = 0;
  for (const Case& c :
       {Case{"<axis xyz=\"0 1 0\"/>", "<axis/>", "'prob3_joint2': its <axis xyz> is missing"},
        Case{"<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 0\"/>", "'prob3_joint1': its <axis xyz>"},
        // urdfdom itself refuses these two:
        Case{"xyz=\"0 0 0.29\"", "xyz=\"0 0 nan\"", "urdfdom could not parse it"},
        Case{"lower=\"-2.95903\"", "lower=\"-inf\"", "urdfdom could not parse it"}}) {
    std::string text = good;
    const size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, std::string(c.from).size(), c.to);
    const std::string file = ::testing::TempDir() + "/nan_" + std::to_string(n++) + ".urdf";
    std::ofstream(file) << text;
    for (const char* plugin : {"arm_prob3_kinematics", "arm_prob3_analytic_kinematics"}) {
      auto k = loadKinematics(plugin, {{"Urdf", file}});
      ASSERT_FALSE(k.status.ok()) << plugin << " accepted " << c.to;
      EXPECT_THAT(k.status.message(), HasSubstr(c.expected)) << plugin;
      EXPECT_THAT(k.status.message(), HasSubstr(file)) << plugin;
    }
  }
}

}  // namespace

namespace {

// A seed is a hint (issue 11): outside the limits it is clamped into them, in both plugins;
// a wrong size or a non-finite value stays an error. A line's start outside them is refused.
TEST_P(EachKinematicsPlugin, ASeedOutsideTheLimitsIsClamped) {
  const std::vector<double> truth = {0, 0.3, 1.3, 0, 1.5415927, 2.9};
  star::Transform3D pose;
  ASSERT_TRUE(k->computeDirectKinematics(truth, pose).ok());
  std::vector<double> seed = truth;
  seed[5] = k->limits().upper[5] + 0.016;  // a measured state a hair beyond the limit
  std::vector<double> q;
  auto r = k->computeInverseKinematics(pose, q, seed);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(q[5], 2.9, 1e-6);
  seed[5] = NAN;
  EXPECT_EQ(k->computeInverseKinematics(pose, q, seed).code, star::KinematicsStatus::InvalidInput);
  EXPECT_EQ(k->computeInverseKinematics(pose, q, std::vector<double>(5, 0.0)).code,
            star::KinematicsStatus::InvalidInput);
  seed[5] = k->limits().upper[5] + 0.016;
  star::Transform3D start;
  ASSERT_TRUE(k->computeDirectKinematics(seed, start).ok());  // FK is defined everywhere
  star::manipulation_msgs::JointTrajectory traj;
  auto line = k->computeLinearTrajectory(start, pose, traj, seed);
  EXPECT_EQ(line.code, star::KinematicsStatus::InvalidInput);
  EXPECT_THAT(line.message, HasSubstr("outside its limits"));
}

// The zero-seed overload (the base class's): the arm upright as the seed, the output vector
// doubling as the seed without harm.
TEST_P(EachKinematicsPlugin, TheZeroSeedOverloadSeedsWithTheArmUpright) {
  const std::vector<double> truth = {0.1, 0.2, 0.3, 0.1, 0.4, 0.1};  // near upright
  star::Transform3D pose;
  ASSERT_TRUE(k->computeDirectKinematics(truth, pose).ok());
  std::vector<double> q = {9, 9, 9};  // any size and content before
  const auto r = k->computeInverseKinematics(pose, q);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(q.size(), 6u);
  const Eigen::Isometry3d got = prob3ref::fk(arr(q)), want = prob3ref::fk(arr(truth));
  EXPECT_LT((got.translation() - want.translation()).norm(), 1e-5);       // KDL's Epsilon
  for (size_t j = 0; j < 6; ++j) EXPECT_NEAR(q[j], truth[j], 1e-3) << j;  // the upright branch
}

STAR_FOR_EACH_KINEMATICS_PLUGIN(EachKinematicsPlugin);

}  // namespace
