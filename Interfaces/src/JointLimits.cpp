#include "star/JointLimits.hpp"

#include <cmath>
#include <sstream>

namespace star {

JointLimitCheck checkJointLimits(const JointLimits& limits, const std::vector<double>& positions,
                                 double slack) {
  JointLimitCheck c;
  const size_t n = limits.lower.size();
  if (positions.size() != n || limits.upper.size() != n) {
    c.code = JointLimitCheck::Code::WrongSize;
    c.size = positions.size();
    return c;
  }
  for (size_t j = 0; j < n; ++j) {
    const double q = positions[j];
    if (!std::isfinite(q)) {
      c.code = JointLimitCheck::Code::NotFinite;
    } else if (q < limits.lower[j] - slack || q > limits.upper[j] + slack) {
      c.code = JointLimitCheck::Code::OutsideLimits;
    } else {
      continue;
    }
    c.joint = j;
    c.value = q;
    return c;
  }
  return c;
}

std::string describe(const JointLimitCheck& c, const JointLimits& limits) {
  std::ostringstream os;
  switch (c.code) {
    case JointLimitCheck::Code::Ok:
      return {};
    case JointLimitCheck::Code::WrongSize:
      os << c.size << " joint values for a " << limits.lower.size() << "-joint arm";
      break;
    case JointLimitCheck::Code::NotFinite:
      os << "joint " << c.joint + 1 << " is not finite (" << c.value << ")";
      break;
    case JointLimitCheck::Code::OutsideLimits:
      os << "joint " << c.joint + 1 << " = " << c.value << " rad is outside its limits ["
         << limits.lower[c.joint] << ", " << limits.upper[c.joint] << "]";
      break;
  }
  return os.str();
}

Status checkJointLimits(const JointLimits& limits, const std::vector<double>& positions,
                        const char* what, double slack) {
  const JointLimitCheck c = checkJointLimits(limits, positions, slack);
  if (c.ok()) return Status::Ok();
  return Status::Failure(std::string(what) + ": " + describe(c, limits));
}

}  // namespace star
