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
    case KinematicsStatus::Collision:
      return "collision";
  }
  return "?";
}

}  // namespace star

#include "star/ArmInterface.hpp"

namespace star {

const char* toString(ArmStatusCode s) {
  switch (s) {
    case ArmStatusCode::Disconnected:
      return "disconnected";
    case ArmStatusCode::Ready:
      return "ready";
    case ArmStatusCode::Moving:
      return "moving";
    case ArmStatusCode::Stopped:
      return "stopped";
    case ArmStatusCode::Fault:
      return "fault";
  }
  return "?";
}

const char* toString(ArmResult::Code c) {
  switch (c) {
    case ArmResult::Code::Ok:
      return "ok";
    case ArmResult::Code::NotConnected:
      return "not connected";
    case ArmResult::Code::Refused:
      return "refused";
    case ArmResult::Code::InvalidSetpoint:
      return "invalid setpoint";
    case ArmResult::Code::Timeout:
      return "timeout";
    case ArmResult::Code::CommunicationError:
      return "communication error";
  }
  return "?";
}

}  // namespace star
