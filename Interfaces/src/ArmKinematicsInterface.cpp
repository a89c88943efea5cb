#include "star/ArmKinematicsInterface.hpp"

namespace star {

const char* toString(KinematicsStatus s) {
  switch (s) {
    case KinematicsStatus::Success:
      return "success";
    case KinematicsStatus::InvalidInput:
      return "invalid input";
    case KinematicsStatus::NoSolutionWithinLimits:
      return "no solution within limits";
    case KinematicsStatus::DidNotConverge:
      return "did not converge";
    case KinematicsStatus::Discontinuity:
      return "discontinuity";
    case KinematicsStatus::LimitsExceeded:
      return "limits exceeded";
  }
  return "?";
}

}  // namespace star
