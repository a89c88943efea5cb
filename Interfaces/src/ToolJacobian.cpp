// The numerical Jacobian every kinematics plugin has until it gives the exact one.
#include <cmath>

#include "star/ArmKinematicsInterface.hpp"

namespace star {

namespace {

// h balances truncation (h^2) against rounding (1e-16 / h) for FK values of order 1.
constexpr double kStep = 1e-6;

// The rotation vector of a small rotation R = Rb * Ra^T (skew part / sin), about 2 h long.
void rotationDifference(const Transform3D& a, const Transform3D& b, double w[3]) {
  double r[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double v = 0;
      for (int k = 0; k < 3; ++k) v += b.r(i, k) * a.r(j, k);
      r[i * 3 + j] = v;
    }
  w[0] = 0.5 * (r[7] - r[5]);
  w[1] = 0.5 * (r[2] - r[6]);
  w[2] = 0.5 * (r[3] - r[1]);
  const double s = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  if (s > 0) {
    const double angle = std::asin(std::fmin(s, 1.0));
    for (int i = 0; i < 3; ++i) w[i] *= angle / s;
  }
}

}  // namespace

KinematicsResult ArmKinematicsInterface::computeJacobian(const std::vector<double>& jointState,
                                                         ToolJacobian& jacobian) {
  if (Status bad = checkJointValues(jointState, jointCount(), "jacobian"); !bad)
    return KinematicsResult::failure(KinematicsStatus::InvalidInput, bad.message());
  jacobian.reset(jointCount());
  std::vector<double> q = jointState;
  Transform3D plus, minus;
  for (size_t j = 0; j < q.size(); ++j) {
    q[j] = jointState[j] + kStep;
    if (KinematicsResult r = computeDirectKinematics(q, plus); !r.ok()) return r;
    q[j] = jointState[j] - kStep;
    if (KinematicsResult r = computeDirectKinematics(q, minus); !r.ok()) return r;
    q[j] = jointState[j];
    double w[3];
    rotationDifference(minus, plus, w);
    for (size_t i = 0; i < 3; ++i) {
      jacobian(i, j) = (plus.position()[i] - minus.position()[i]) / (2 * kStep);
      jacobian(i + 3, j) = w[i] / (2 * kStep);
    }
  }
  return KinematicsResult::success();
}

}  // namespace star
