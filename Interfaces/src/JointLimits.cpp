#include "star/JointLimits.hpp"

#include <cmath>
#include <sstream>

namespace star {

namespace {

// Size, then each joint in turn: not finite, or (with `limits`) outside them.
JointLimitCheck check(const std::vector<double>& values, size_t joints, const JointLimits* limits,
                      double slack) {
  JointLimitCheck c;
  if (values.size() != joints || (limits && limits->upper.size() != joints)) {
    c.code = JointLimitCheck::Code::WrongSize;
    c.size = values.size();
    c.joints = joints;
    return c;
  }
  for (size_t j = 0; j < joints; ++j) {
    const double q = values[j];
    if (!std::isfinite(q)) {
      c.code = JointLimitCheck::Code::NotFinite;
    } else if (limits && !limits->contains(j, q, slack)) {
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

std::string describe(const JointLimitCheck& c, const JointLimits* limits) {
  std::ostringstream os;
  switch (c.code) {
    case JointLimitCheck::Code::Ok:
      return {};
    case JointLimitCheck::Code::WrongSize:
      os << c.size << (c.size == 1 ? " joint value" : " joint values") << " for a " << c.joints
         << "-joint arm";
      break;
    case JointLimitCheck::Code::NotFinite:
      os << "joint " << c.joint + 1 << " is not finite (" << c.value << ")";
      break;
    case JointLimitCheck::Code::OutsideLimits:
      os << "joint " << c.joint + 1 << " = " << c.value << " rad is outside its limits";
      if (limits) os << " [" << limits->lower[c.joint] << ", " << limits->upper[c.joint] << "]";
      break;
  }
  return os.str();
}

Status asStatus(const JointLimitCheck& c, const JointLimits* limits, const char* what) {
  if (c.ok()) return Status::Ok();
  return Status::Failure(std::string(what) + ": " + describe(c, limits));
}

}  // namespace

JointLimitCheck checkJointLimits(const JointLimits& limits, const std::vector<double>& positions,
                                 double slack) {
  return check(positions, limits.lower.size(), &limits, slack);
}

JointLimitCheck checkJointValues(const std::vector<double>& values, size_t joints) {
  return check(values, joints, nullptr, 0);
}

std::string describe(const JointLimitCheck& c, const JointLimits& limits) {
  return describe(c, &limits);
}

std::string describe(const JointLimitCheck& c) { return describe(c, nullptr); }

Status checkJointLimits(const JointLimits& limits, const std::vector<double>& positions,
                        const char* what, double slack) {
  return asStatus(checkJointLimits(limits, positions, slack), &limits, what);
}

Status checkJointValues(const std::vector<double>& values, size_t joints, const char* what) {
  return asStatus(checkJointValues(values, joints), nullptr, what);
}

}  // namespace star
