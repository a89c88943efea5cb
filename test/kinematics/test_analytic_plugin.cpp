// The closed-form kinematics plugin: against the KDL plugin, the truth, the singularities, and a
// chain that is not of its form.
#include <fstream>

#include "LineChecks.hpp"

namespace {

using namespace startest;

const char* kAnalytic = kAnalyticPlugin;

// k: the KDL plugin, a: the closed form.
class AnalyticPlugin : public KinematicsPluginTest {
 protected:
  void SetUp() override {
    KinematicsPluginTest::SetUp();
    a = load(kAnalytic);
  }
  star::ArmKinematicsInterface* a = nullptr;
};

TEST_F(AnalyticPlugin, ForwardKinematicsAgreesWithKdlPlugin) {
  std::mt19937 rng(21);
  for (int i = 0; i < 10000; ++i) {
    const Q q = prob3ref::randomWithinLimits(rng);
    Transform3D pa, pk;
    ASSERT_TRUE(a->computeDirectKinematics(vec(q), pa).ok());
    ASSERT_TRUE(k->computeDirectKinematics(vec(q), pk).ok());
    ASSERT_LT(star::positionDistance(pa, pk), 1e-9) << i;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(pa.r(r, c), pk.r(r, c), 1e-9) << i;
  }
  EXPECT_EQ(a->jointNames(), k->jointNames());
  EXPECT_EQ(a->limits().upper, k->limits().upper);
}

// Every returned solution within limits and matching the pose; the truth among them.
void expectSolutions(star::ArmKinematicsInterface& a, const Q& truth, const std::string& label,
                     double truthTolerance = 1e-9) {
  const Eigen::Isometry3d ref = prob3ref::fk(truth);
  std::vector<std::vector<double>> all;
  const auto r = a.computeInverseKinematicsAll(star::fromEigen(ref), all);
  ASSERT_TRUE(r.ok()) << label << ": " << r.message;
  bool found = false;
  for (const auto& s : all) {
    for (double v : s) ASSERT_TRUE(std::isfinite(v)) << label;
    ASSERT_TRUE(prob3ref::withinLimits(arr(s), -1e-12)) << label;
    const Eigen::Isometry3d got = prob3ref::fk(arr(s));
    ASSERT_LT((got.translation() - ref.translation()).norm(), 1e-9) << label;
    ASSERT_LT(rotationAngle(got.linear(), ref.linear()), 1e-9) << label;
    double d = 0;
    for (size_t j = 0; j < 6; ++j) d = std::max(d, std::fabs(s[j] - truth[j]));
    found = found || d < truthTolerance;
  }
  EXPECT_TRUE(found) << label << ": the truth is not among " << all.size() << " solutions";
}

TEST_F(AnalyticPlugin, InverseKinematicsFindsTheTruthAmongAllSolutions) {
  std::mt19937 rng(22);
  size_t total = 0;
  for (int i = 0; i < 100000; ++i) {
    const Q q = prob3ref::randomWithinLimits(rng);
    if (std::fabs(std::sin(q[4])) < 1e-6) continue;  // the wrist-singular ones are tested below
    expectSolutions(*a, q, "configuration " + std::to_string(i));
    if (HasFatalFailure() || HasFailure()) return;
    std::vector<std::vector<double>> all;
    a->computeInverseKinematicsAll(star::fromEigen(prob3ref::fk(q)), all);
    total += all.size();
  }
  std::cout << "[ measured ] " << double(total) / 100000 << " solutions within limits per pose\n";
}

TEST_F(AnalyticPlugin, SingularConfigurationsGiveValidSolutions) {
  const std::vector<std::pair<const char*, Q>> cases = {
      {"wrist straight (q5 = 0)", {0.3, 0.4, 1.0, 0.7, 0.0, -0.2}},
      {"wrist nearly straight", {0.3, 0.4, 1.0, 0.7, 1e-9, -0.2}},
      {"elbow straight (q3 = 0)", {0.3, 0.4, 0.0, 0.7, 1.0, -0.2}},
      {"wrist centre on the joint-1 axis", {0.5, 0.0, 0.0, 0.7, 1.0, -0.2}},
      {"all zero (every singularity at once)", {0, 0, 0, 0, 0, 0}},
      {"folded wrist centre on the axis", {0.2, 0.6, -1.2, 0.3, 0.8, 0.1}},
  };
  for (const auto& [label, q] : cases) {
    const Eigen::Isometry3d ref = prob3ref::fk(q);
    std::vector<std::vector<double>> all;
    const auto r = a->computeInverseKinematicsAll(star::fromEigen(ref), all);
    ASSERT_TRUE(r.ok()) << label << ": " << r.message;
    ASSERT_FALSE(all.empty()) << label;
    for (const auto& s : all) {
      for (double v : s) ASSERT_TRUE(std::isfinite(v)) << label;
      const Eigen::Isometry3d got = prob3ref::fk(arr(s));
      EXPECT_LT((got.translation() - ref.translation()).norm(), 1e-9) << label;
      EXPECT_LT(rotationAngle(got.linear(), ref.linear()), 1e-8) << label;
    }
    std::vector<double> single;
    ASSERT_TRUE(a->computeInverseKinematics(star::fromEigen(ref), single, vec(q)).ok()) << label;
    const Eigen::Isometry3d got = prob3ref::fk(arr(single));
    EXPECT_LT((got.translation() - ref.translation()).norm(), 1e-9) << label;
  }
}

TEST_F(AnalyticPlugin, SingleAnswerIsTheSolutionNearestTheSeed) {
  std::mt19937 rng(23);
  for (int i = 0; i < 2000; ++i) {
    const Q q = prob3ref::randomWithinLimits(rng, 0.05);
    if (std::fabs(std::sin(q[4])) < 1e-3) continue;
    std::vector<double> got;
    ASSERT_TRUE(a->computeInverseKinematics(star::fromEigen(prob3ref::fk(q)), got, vec(q)).ok());
    for (size_t j = 0; j < 6; ++j) ASSERT_NEAR(got[j], q[j], 1e-8) << i;
  }
}

// A seed halfway between two branches' solutions (plus noise): the answer must be the in-limit
// solution nearest the seed in joint space, among the reference's eight branches. (No joint
// range of the P-Rob 3 spans 2 pi, so there are no 2 pi copies to consider.)
TEST_F(AnalyticPlugin, SingleAnswerIsTheSolutionNearestASeedBetweenBranches) {
  std::mt19937 rng(25);
  std::uniform_real_distribution<double> noise(-0.1, 0.1);
  int compared = 0, otherThanEitherNeighbour = 0;
  for (int i = 0; i < 4000 && compared < 1000; ++i) {
    const Q q = prob3ref::randomWithinLimits(rng, 0.05);
    const Eigen::Isometry3d pose = prob3ref::fk(q);
    std::vector<Q> solutions;
    for (int b = 0; b < 8; ++b)
      if (auto s = prob3ref::ik(pose, {bool(b & 1), bool(b & 2), bool(b & 4)}))
        if (prob3ref::withinLimits(*s)) solutions.push_back(*s);
    if (solutions.size() < 2) continue;
    const Q& u = solutions[rng() % solutions.size()];
    const Q& v = solutions[rng() % solutions.size()];
    Q seed{};
    for (size_t j = 0; j < 6; ++j)  // a seed within the limits, so that no clamping interferes
      seed[j] =
          std::clamp(0.5 * (u[j] + v[j]) + noise(rng), prob3ref::kLower[j], prob3ref::kUpper[j]);
    auto distance = [&](const Q& c) {
      double d = 0;
      for (size_t j = 0; j < 6; ++j) d += (c[j] - seed[j]) * (c[j] - seed[j]);
      return d;
    };
    std::sort(solutions.begin(), solutions.end(),
              [&](const Q& x, const Q& y) { return distance(x) < distance(y); });
    if (distance(solutions[1]) - distance(solutions[0]) < 1e-6) continue;  // a tie: either is right
    std::vector<double> got;
    const auto r = a->computeInverseKinematics(star::fromEigen(pose), got, vec(seed));
    ASSERT_TRUE(r.ok()) << i << ": " << r.message;
    for (size_t j = 0; j < 6; ++j)
      ASSERT_NEAR(got[j], solutions[0][j], 1e-7) << i << " joint " << j;
    if (solutions[0] != u && solutions[0] != v) ++otherThanEitherNeighbour;
    ++compared;
  }
  EXPECT_EQ(compared, 1000);
  std::cout << "[ measured ] " << otherThanEitherNeighbour
            << " of 1000 seeds were nearest a third branch\n";
}

TEST_F(AnalyticPlugin, OutOfReachIsAClearFailure) {
  std::vector<double> q;
  const auto r = a->computeInverseKinematics(Transform3D::fromXYZRPY(1.5, 0, 0.5, 0, M_PI, 0), q);
  EXPECT_EQ(r.code, KinematicsStatus::NoSolutionWithinLimits);
  EXPECT_THAT(r.message, HasSubstr("out of reach"));
  const auto nan = a->computeInverseKinematics(Transform3D::fromXYZRPY(NAN, 0, 0.5, 0, 0, 0), q);
  EXPECT_EQ(nan.code, KinematicsStatus::InvalidInput);
}

TEST_F(AnalyticPlugin, LineFollowsTheStartBranchAndSaysWhereItLeavesTheWorkspace) {
  const Q ready = {0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0};
  Transform3D start;
  ASSERT_TRUE(a->computeDirectKinematics(vec(ready), start).ok());
  star::manipulation_msgs::JointTrajectory traj;
  const auto r = a->computeLinearTrajectory(
      start, Transform3D::fromXYZRPY(1.0, 0.0, 0.3, M_PI, 0, M_PI), traj, vec(ready));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.code, KinematicsStatus::NoSolutionWithinLimits);
  EXPECT_THAT(r.message, HasSubstr("branch of the start (shoulder front, elbow +, wrist +)"));
  EXPECT_THAT(r.message, HasSubstr("waypoint"));
  EXPECT_GT(r.report.completedFraction, 0.1);
  EXPECT_LT(r.report.completedFraction, 1.0);
  EXPECT_TRUE(traj.points.empty());
}

TEST_F(AnalyticPlugin, LinesMatchTheKdlPluginsAlongTheWay) {
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> u(-1, 1);
  int compared = 0;
  while (compared < 50) {
    const Q q0 = prob3ref::randomWithinLimits(rng, 0.2);
    if (std::fabs(q0[4]) < 0.3 || std::fabs(q0[2]) < 0.3) continue;
    const Eigen::Isometry3d s = prob3ref::fk(q0);
    Eigen::Isometry3d g = s;
    g.translation() += Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized() * 0.15;
    if (!prob3ref::lineFeasibleOnBranch(q0, g, 0.05, 0.15, 0.08)) continue;
    star::manipulation_msgs::JointTrajectory ta, tk;
    const auto ra = a->computeLinearTrajectory(star::fromEigen(s), star::fromEigen(g), ta, vec(q0));
    const auto rk = k->computeLinearTrajectory(star::fromEigen(s), star::fromEigen(g), tk, vec(q0));
    ASSERT_TRUE(ra.ok()) << ra.message;
    ASSERT_TRUE(rk.ok()) << rk.message;
    // Every point and midpoint of both lines on the line, within the limits and the margins.
    expectGoodLine(ta, q0, g, limitMargin(*a), "closed form, line " + std::to_string(compared));
    expectGoodLine(tk, q0, g, limitMargin(*k), "KDL, line " + std::to_string(compared));
    if (HasFailure()) return;
    const Eigen::Isometry3d ea = prob3ref::fk(arr(ta.points.back().positions));
    EXPECT_LT((ea.translation() - g.translation()).norm(), 1e-9);
    const Eigen::Isometry3d ek = prob3ref::fk(arr(tk.points.back().positions));
    EXPECT_LT((ek.translation() - g.translation()).norm(), 1e-8) << "KDL";
    // Same branch: the same goal joints, up to the numerical solver's tolerance.
    for (size_t j = 0; j < 6; ++j)
      EXPECT_NEAR(ta.points.back().positions[j], tk.points.back().positions[j], 1e-4);
    EXPECT_LE(ra.report.maxPathDeviation_m, 0.001);
    ++compared;
  }
}

TEST(AnalyticPluginSetup, RefusesAChainWithAWristOffset) {
  std::ifstream in(STAR_SOURCE_DIR "/urdf/prob3.urdf");
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "<origin xyz=\"0 0 0.1455\" rpy=\"0 0 0\"/>";
  ASSERT_NE(urdf.find(from), std::string::npos);
  urdf.replace(urdf.find(from), from.size(), "<origin xyz=\"0.02 0 0.1455\" rpy=\"0 0 0\"/>");
  const std::string path = ::testing::TempDir() + "/prob3_wrist_offset.urdf";
  std::ofstream(path) << urdf;
  auto loaded = loadKinematics(kAnalytic, {{"Urdf", path}});
  ASSERT_FALSE(loaded.status.ok());
  EXPECT_THAT(loaded.status.message(), HasSubstr("not of the P-Rob 3's closed-form kind"));
  EXPECT_THAT(loaded.status.message(), HasSubstr("prob3_joint5"));
  EXPECT_THAT(loaded.status.message(), HasSubstr("off the base z axis"));
  // The KDL plugin takes the same chain: it has no such assumption.
  EXPECT_TRUE(loadKinematics("arm_prob3_kinematics", {{"Urdf", path}}).status.ok());
}

}  // namespace
