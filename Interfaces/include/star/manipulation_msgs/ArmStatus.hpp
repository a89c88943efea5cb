#pragma once
// What the arm driver says about the motion it was asked for.
#include <cstdint>
#include <string>
#include <vector>

#include "star/TopicTypeName.hpp"
#include "star/Transform3D.hpp"

namespace star::manipulation_msgs {

struct ArmStatus {
  enum class State {
    Idle,    // ready for a command (sent once the arm's state is known, and after each motion)
    Moving,  // progress of the running motion
    Done,    // the motion ended and the arm settled
    Error,   // a command was refused or a motion was aborted; `reason` says why
  };
  State state = State::Idle;
  uint64_t command_id = 0;  // the ToolMotionCommand this answers (0: none)
  size_t waypoint = 0, waypoints = 0;
  double progress = 0;  // 0..1 of the trajectory's duration
  Transform3D tcp;      // measured tool pose
  double distance_to_goal_m = 0;
  double max_path_deviation_m = 0;  // executed: the measured tool's, for straight lines
  // Planned: the sent setpoints' (their forward kinematics) deviation from the line.
  double planned_max_path_deviation_m = 0;
  double duration_s = 0;          // of the motion so far (trajectory time)
  double planned_duration_s = 0;  // of the running trajectory, as planned
  std::vector<double> joints;     // measured
  std::string reason;
};

inline const char* toString(ArmStatus::State s) {
  switch (s) {
    case ArmStatus::State::Idle:
      return "idle";
    case ArmStatus::State::Moving:
      return "moving";
    case ArmStatus::State::Done:
      return "done";
    case ArmStatus::State::Error:
      return "error";
  }
  return "?";
}

}  // namespace star::manipulation_msgs

STAR_TOPIC_TYPE_NAME(star::manipulation_msgs::ArmStatus);
