#include "star/manipulation_msgs/JogCommand.hpp"

#include <cmath>
#include <sstream>

namespace star::manipulation_msgs {

namespace {

// The first value of [values, values + n) that is not finite, into `c`; false if there is none.
bool firstNotFinite(const double* values, size_t n, bool inTwist, JogCommandCheck& c) {
  for (size_t i = 0; i < n; ++i) {
    if (std::isfinite(values[i])) continue;
    c.code = JogCommandCheck::Code::NotFinite;
    c.index = i;
    c.value = values[i];
    c.inTwist = inTwist;
    return true;
  }
  return false;
}

}  // namespace

JogCommandCheck checkJogCommand(const JogCommand& command, size_t joints) {
  JogCommandCheck c;
  if (!isKnown(command.frame)) {
    c.code = JogCommandCheck::Code::UnknownFrame;
    c.value = static_cast<double>(static_cast<int>(command.frame));
    return c;
  }
  const bool joint = command.frame == JogCommand::Frame::Joint;
  if (command.velocities.size() != (joint ? joints : 0)) {
    c.code = JogCommandCheck::Code::WrongSize;
    c.size = command.velocities.size();
    c.joints = joints;
    c.inTwist = !joint;
    return c;
  }
  if (firstNotFinite(command.velocities.data(), command.velocities.size(), false, c)) return c;
  if (firstNotFinite(command.twist.data(), command.twist.size(), true, c)) return c;
  // A joint jog moves by its velocities only: a twist beside them is a sender's mistake (which
  // of the two it meant is not known), refused rather than ignored.
  for (size_t i = 0; joint && i < command.twist.size(); ++i)
    if (command.twist[i] != 0) {
      c.code = JogCommandCheck::Code::TwistWithJoints;
      c.index = i;
      c.value = command.twist[i];
      c.inTwist = true;
      return c;
    }
  // Written so that NaN fails too.
  if (!(command.speed > 0 && command.speed <= 1)) {
    c.code = JogCommandCheck::Code::SpeedOutOfRange;
    c.value = command.speed;
  }
  return c;
}

std::string describe(const JogCommandCheck& c) {
  std::ostringstream os;
  switch (c.code) {
    case JogCommandCheck::Code::Ok:
      return {};
    case JogCommandCheck::Code::UnknownFrame:
      os << "frame " << c.value << " is none of joint (0), base (1), tool (2)";
      break;
    case JogCommandCheck::Code::WrongSize:
      if (c.inTwist)
        os << c.size << " velocities with a twist frame (a twist jog gives the twist only)";
      else
        os << c.size << (c.size == 1 ? " velocity" : " velocities") << " for a " << c.joints
           << "-joint arm";
      break;
    case JogCommandCheck::Code::NotFinite:
      os << (c.inTwist ? "twist[" : "velocities[") << c.index << "] is not finite (" << c.value
         << ")";
      break;
    case JogCommandCheck::Code::SpeedOutOfRange:
      os << "speed " << c.value << " is outside (0, 1]";
      break;
    case JogCommandCheck::Code::TwistWithJoints:
      os << "twist[" << c.index << "] is " << c.value
         << " with the joint frame (a joint jog gives its velocities only)";
      break;
  }
  return os.str();
}

}  // namespace star::manipulation_msgs
