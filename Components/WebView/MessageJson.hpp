#pragma once
// The messages the page sees, as JSON (m, rad, s; poses as xyz, rpy about the fixed axes and the
// row-major rotation matrix, so that the page needs no convention of its own), and the goal the
// page sends, read back with every field checked.
#include <nlohmann/json.hpp>

#include <string>

#include "star/Status.hpp"
#include "star/manipulation_msgs/ArmStatus.hpp"
#include "star/manipulation_msgs/JogCommand.hpp"
#include "star/manipulation_msgs/JointState.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"
#include "star/manipulation_msgs/PlannedTrajectory.hpp"
#include "star/manipulation_msgs/ToolMotionCommand.hpp"

namespace star::web_view {

nlohmann::json toJson(const Transform3D& t);
nlohmann::json toJson(const manipulation_msgs::JointState& s);
nlohmann::json toJson(const manipulation_msgs::ArmStatus& s);
nlohmann::json toJson(const manipulation_msgs::JointTrajectory& t);
nlohmann::json toJson(const manipulation_msgs::PlannedTrajectory& p);
nlohmann::json toJson(const manipulation_msgs::ToolMotionCommand& c);

// A goal from the page: {"x","y","z","roll","pitch","yaw" (numbers), "motion": "LINEAR" |
// "JOINT", "speed_scale": (0, 1]}. Everything but the id and the mode; the failure names the
// field and what is wrong with it.
Expected<manipulation_msgs::ToolMotionCommand> goalFromJson(const std::string& body);

// A jog from a page or a script: {"frame": "base" | "tool" | "joint", "twist": [6 numbers]
// (base, tool) | "velocities": [a number per joint] (joint), "speed": (0, 1]}. Everything but
// source and issued_at; `joints` (0: not known yet) bounds the velocities' count. The failure
// names the field and what is wrong with it (docs/webview.md).
Expected<manipulation_msgs::JogCommand> jogFromJson(const std::string& body, size_t joints);

}  // namespace star::web_view
