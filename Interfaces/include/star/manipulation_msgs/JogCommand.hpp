#pragma once
// "Move this way while I hold the button": a jog of the arm on the topic `jog_command`, sent 10
// to 100 times a second for as long as the user holds a key, a button or a gamepad's stick. The
// driver moves each joint at the commanded velocity (or the tool at the commanded twist), slows
// and stops by itself near singularities, joint limits and obstacles, and stops when no command
// came for its deadman time: a sender stops the arm by no longer sending (docs/application.md,
// jogging).
#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "star/TopicTypeName.hpp"

namespace star::manipulation_msgs {

struct JogCommand {
  enum class Frame {
    Joint,  // `velocities`: one per joint, base to tip, rad/s
    Base,   // `twist` of the tool centre point in the base frame
    Tool,   // `twist` of the tool centre point in the tool's own frame
  };
  Frame frame = Frame::Joint;
  std::vector<double> velocities;  // Joint: rad/s; empty for the twist frames
  // Base, Tool: vx vy vz (m/s), wx wy wz (rad/s); all zero for Joint. A fixed size, so that a
  // twist needs no allocation on its way.
  std::array<double, 6> twist{};
  double speed = 1.0;    // (0, 1]: the fraction of `velocities` or `twist` to move at
  std::string source;    // who jogs (a page, a gamepad node): in the driver's log
  double issued_at = 0;  // s on the sender's clock (0: when the driver reads it)

  // The tool at `twist` in `frame` (Base or Tool), or the joints at `velocities`, at `speed`.
  static JogCommand ofTwist(Frame frame, const std::array<double, 6>& twist, double speed = 1) {
    JogCommand c;
    c.frame = frame;
    c.twist = twist;
    c.speed = speed;
    return c;
  }
  static JogCommand ofJoints(std::vector<double> velocities, double speed = 1) {
    JogCommand c;
    c.velocities = std::move(velocities);
    c.speed = speed;
    return c;
  }
};

inline const char* toString(JogCommand::Frame f) {
  switch (f) {
    case JogCommand::Frame::Joint:
      return "joint";
    case JogCommand::Frame::Base:
      return "base";
    case JogCommand::Frame::Tool:
      return "tool";
  }
  return "?";  // a number from outside (a transport) that is none of them: refused
}

inline bool isKnown(JogCommand::Frame f) {
  return f == JogCommand::Frame::Joint || f == JogCommand::Frame::Base ||
         f == JogCommand::Frame::Tool;
}

// The first thing wrong with a jog command, as a value: checking never allocates (the driver
// checks each command in its periodic task); only describe() does.
struct JogCommandCheck {
  enum class Code {
    Ok,
    UnknownFrame,     // `value`: the frame's number
    WrongSize,        // `size` velocities for an arm of `joints` (a twist frame: none allowed)
    NotFinite,        // velocities[index] or twist[index] (`inTwist`) is NaN or infinite
    SpeedOutOfRange,  // `value`: the speed, outside (0, 1]
    TwistWithJoints,  // twist[index] is `value`, not 0, in the joint frame
  };
  Code code = Code::Ok;
  size_t index = 0, size = 0, joints = 0;
  bool inTwist = false;
  double value = 0;
  bool ok() const { return code == Code::Ok; }
};

JogCommandCheck checkJogCommand(const JogCommand& command, size_t joints);
// "speed 0 is outside (0, 1]", "5 velocities for a 6-joint arm", "twist[2] is not finite (nan)";
// empty for Ok.
std::string describe(const JogCommandCheck& check);

}  // namespace star::manipulation_msgs

STAR_TOPIC_TYPE_NAME(star::manipulation_msgs::JogCommand);
