// computeJacobian of both plugins against the independent reference's FK differentiated
// numerically, the default (numerical) implementation against the exact ones, and bad input.
#include <cmath>
#include <limits>
#include <random>

#include "KinematicsFixture.hpp"

namespace {

using startest::EachKinematicsPlugin;

// The reference FK's twist per joint by central differences (h = 1e-6: error ~1e-10).
Eigen::Matrix<double, 6, 6> referenceJacobian(const prob3ref::Q& q) {
  Eigen::Matrix<double, 6, 6> out;
  const double h = 1e-6;
  for (size_t j = 0; j < 6; ++j) {
    prob3ref::Q a = q, b = q;
    a[j] += h;
    b[j] -= h;
    const Eigen::Isometry3d fa = prob3ref::fk(a), fb = prob3ref::fk(b);
    out.block<3, 1>(0, static_cast<int>(j)) = (fa.translation() - fb.translation()) / (2 * h);
    const Eigen::AngleAxisd w(fa.linear() * fb.linear().transpose());
    out.block<3, 1>(3, static_cast<int>(j)) = w.axis() * w.angle() / (2 * h);
  }
  return out;
}

double largestDifference(const star::ToolJacobian& got, const Eigen::Matrix<double, 6, 6>& want) {
  double worst = 0;
  for (size_t r = 0; r < 6; ++r)
    for (size_t c = 0; c < 6; ++c)
      worst =
          std::max(worst, std::fabs(got(r, c) - want(static_cast<int>(r), static_cast<int>(c))));
  return worst;
}

TEST_P(EachKinematicsPlugin, JacobianIsTheReferenceFksDerivative) {
  std::mt19937 rng(28);
  star::ToolJacobian j;
  for (int i = 0; i < 200; ++i) {
    const prob3ref::Q q = prob3ref::randomWithinLimits(rng);
    ASSERT_TRUE(k->computeJacobian(startest::vec(q), j).ok());
    ASSERT_EQ(j.joints(), 6u);
    EXPECT_LT(largestDifference(j, referenceJacobian(q)), 1e-7) << "configuration " << i;
  }
  // Singular ones too: the wrist straight (q5 = 0), the arm stretched (q3 = 0), the wrist
  // centre on the base axis.
  for (const prob3ref::Q q :
       {prob3ref::Q{0.3, 0.5, 0.7, 0.2, 0, 0.1}, prob3ref::Q{0, 0, 0, 0, 0, 0},
        prob3ref::Q{0.4, 0.2, 0, 1.0, 0.6, -0.3}}) {
    ASSERT_TRUE(k->computeJacobian(startest::vec(q), j).ok());
    EXPECT_LT(largestDifference(j, referenceJacobian(q)), 1e-7);
  }
}

TEST_P(EachKinematicsPlugin, JacobianRefusesBadJointValues) {
  star::ToolJacobian j;
  const star::KinematicsResult shortOne = k->computeJacobian({0, 0, 0, 0, 0}, j);
  EXPECT_EQ(shortOne.code, star::KinematicsStatus::InvalidInput);
  EXPECT_THAT(shortOne.message, ::testing::HasSubstr("5 joint values for a 6-joint arm"));
  const star::KinematicsResult nan =
      k->computeJacobian({0, 0, std::numeric_limits<double>::quiet_NaN(), 0, 0, 0}, j);
  EXPECT_EQ(nan.code, star::KinematicsStatus::InvalidInput);
  EXPECT_THAT(nan.message, ::testing::HasSubstr("joint 3 is not finite"));
}

TEST_P(EachKinematicsPlugin, TheDefaultNumericalJacobianAgreesWithTheExactOne) {
  std::mt19937 rng(7);
  star::ToolJacobian exact, numerical;
  for (int i = 0; i < 50; ++i) {
    const std::vector<double> q = startest::vec(prob3ref::randomWithinLimits(rng));
    ASSERT_TRUE(k->computeJacobian(q, exact).ok());
    ASSERT_TRUE(k->star::ArmKinematicsInterface::computeJacobian(q, numerical).ok());
    for (size_t r = 0; r < 6; ++r)
      for (size_t c = 0; c < 6; ++c) EXPECT_NEAR(numerical(r, c), exact(r, c), 1e-7);
  }
}

// Instantiated for both plugins in test_kdl_plugin.cpp (one instantiation per suite and binary).

}  // namespace
