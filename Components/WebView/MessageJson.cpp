#include "MessageJson.hpp"

#include <cmath>
#include <initializer_list>

#include "UntrustedText.hpp"

namespace star::web_view {

namespace mm = manipulation_msgs;
using nlohmann::json;

json toJson(const Transform3D& t) {
  return {{"xyz", t.position()}, {"rpy", t.rpy()}, {"r", t.rotation()}};
}

json toJson(const mm::JointState& s) {
  return {{"stamp", s.stamp}, {"names", s.names}, {"q", s.positions}, {"v", s.velocities}};
}

json toJson(const mm::ArmStatus& s) {
  return {{"state", toString(s.state)},
          {"command_id", s.command_id},
          {"waypoint", s.waypoint},
          {"waypoints", s.waypoints},
          {"progress", s.progress},
          {"tcp", toJson(s.tcp)},
          {"distance_to_goal_m", s.distance_to_goal_m},
          {"max_path_deviation_m", s.max_path_deviation_m},
          {"duration_s", s.duration_s},
          {"planned_duration_s", s.planned_duration_s},
          {"joints", s.joints},
          {"reason", s.reason}};
}

json toJson(const mm::JointTrajectory& t) {
  json points = json::array();
  for (const auto& p : t.points)
    points.push_back({{"q", p.positions}, {"v", p.velocities}, {"t", p.time_from_start}});
  return {{"command_id", t.command_id},
          {"straight_line", t.straight_line},
          {"joint_names", t.joint_names},
          {"duration_s", t.duration()},
          {"points", std::move(points)}};
}

json toJson(const mm::PlannedTrajectory& p) {
  json tcp = json::array();
  for (const Transform3D& t : p.tcp_path) tcp.push_back(t.position());
  return {{"id", p.id},
          {"awaiting_execute", p.awaiting_execute},
          {"start_joints", p.start_joints},
          {"trajectory", toJson(p.trajectory)},
          {"tcp_path", std::move(tcp)},
          {"goal", p.tcp_path.empty() ? json() : toJson(p.tcp_path.back())}};
}

json toJson(const mm::ToolMotionCommand& c) {
  return {{"id", c.id},
          {"mode", toString(c.mode)},
          {"motion", toString(c.motion)},
          {"speed_scale", c.speed_scale},
          {"target", toJson(c.target)}};
}

namespace {

Status numbersInto(const json& j, const char* field, std::vector<double>& out) {
  const auto it = j.find(field);
  if (it == j.end() || !it->is_array())
    return Status::Failure(std::string("jog field '") + field + "' must be an array of numbers");
  for (const json& v : *it) {
    if (!v.is_number())
      return Status::Failure(std::string("jog field '") + field + "' must hold numbers only");
    out.push_back(v.get<double>());
  }
  return Status::Ok();
}

// A field the request does not know is refused, not ignored: a misspelt "sped" or "speedscale"
// would otherwise move the arm at the default speed, which the sender did not ask for.
Status onlyKnownFields(const json& j, std::initializer_list<const char*> known, const char* what) {
  for (const auto& item : j.items()) {
    bool found = false;
    for (const char* k : known) found = found || item.key() == k;
    if (found) continue;
    std::string list;
    for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
    return Status::Failure(std::string(what) + " field '" + printable(item.key(), 40) +
                           "' is unknown (known: " + list + ")");
  }
  return Status::Ok();
}

}  // namespace

Expected<mm::JogCommand> jogFromJson(const std::string& body, size_t joints) {
  const json j = json::parse(body, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Status::Failure("the jog is not a JSON object");
  if (Status bad = onlyKnownFields(j, {"frame", "twist", "velocities", "speed"}, "jog"); !bad)
    return bad;
  mm::JogCommand c;
  const json frame = j.value("frame", json());
  if (frame == "joint")
    c.frame = mm::JogCommand::Frame::Joint;
  else if (frame == "base")
    c.frame = mm::JogCommand::Frame::Base;
  else if (frame == "tool")
    c.frame = mm::JogCommand::Frame::Tool;
  else
    return Status::Failure("jog field 'frame' must be \"base\", \"tool\" or \"joint\"");
  const bool joint = c.frame == mm::JogCommand::Frame::Joint;
  const char* wanted = joint ? "velocities" : "twist";
  const char* other = joint ? "twist" : "velocities";
  if (j.contains(other))
    return Status::Failure(std::string("jog field '") + other + "' does not go with frame " +
                           frame.get<std::string>() + " (give '" + wanted + "')");
  std::vector<double> values;
  if (Status bad = numbersInto(j, wanted, values); !bad) return bad;
  if (joint) {
    c.velocities = values;
  } else {
    if (values.size() != 6)
      return Status::Failure(
          "jog field 'twist' must hold 6 numbers (vx vy vz in m/s, wx wy wz "
          "in rad/s), not " +
          std::to_string(values.size()));
    std::copy(values.begin(), values.end(), c.twist.begin());
  }
  const json speed = j.value("speed", json(1.0));
  if (!speed.is_number()) return Status::Failure("jog field 'speed' must be a number in (0, 1]");
  c.speed = speed.get<double>();
  // The message's own check: the speed's range, finiteness and (when known) the joint count.
  const mm::JogCommandCheck check =
      mm::checkJogCommand(c, joint && joints == 0 ? c.velocities.size() : joints);
  if (!check.ok()) return Status::Failure("jog: " + mm::describe(check));
  return c;
}

Expected<mm::ToolMotionCommand> goalFromJson(const std::string& body) {
  const json j = json::parse(body, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Status::Failure("the goal is not a JSON object");
  if (Status bad = onlyKnownFields(
          j, {"x", "y", "z", "roll", "pitch", "yaw", "motion", "speed_scale"}, "goal");
      !bad)
    return bad;
  double v[6];
  const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (int i = 0; i < 6; ++i) {
    const auto it = j.find(names[i]);
    if (it == j.end() || !it->is_number())
      return Status::Failure(std::string("goal field '") + names[i] + "' must be a number");
    v[i] = it->get<double>();
    if (!std::isfinite(v[i]))
      return Status::Failure(std::string("goal field '") + names[i] + "' is not finite");
  }
  mm::ToolMotionCommand c;
  c.target = Transform3D::fromXYZRPY(v[0], v[1], v[2], v[3], v[4], v[5]);
  const json motion = j.value("motion", json("LINEAR"));
  if (motion == "LINEAR")
    c.motion = mm::ToolMotionCommand::Motion::Linear;
  else if (motion == "JOINT")
    c.motion = mm::ToolMotionCommand::Motion::Joint;
  else
    return Status::Failure("goal field 'motion' must be \"LINEAR\" or \"JOINT\"");
  const json speed = j.value("speed_scale", json(1.0));
  if (!speed.is_number() ||
      !(speed.get<double>() >= mm::kMinSpeedScale && speed.get<double>() <= 1))
    return Status::Failure("goal field 'speed_scale' must be a number in [" +
                           json(mm::kMinSpeedScale).dump() + ", 1]");
  c.speed_scale = speed.get<double>();
  return c;
}

}  // namespace star::web_view
