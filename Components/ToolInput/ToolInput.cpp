// ToolInput: sends the goal poses of its ToolEnd property, one after the other, as
// ToolMotionCommands, and reports the outcome; then it tells the deployment it is done.
#include <nlohmann/json.hpp>

#include <cmath>

#include "star/Component.hpp"
#include "star/manipulation_msgs/ArmStatus.hpp"
#include "star/manipulation_msgs/ToolMotionCommand.hpp"

namespace star::tool_input {

using manipulation_msgs::ArmStatus;
using manipulation_msgs::ToolMotionCommand;

class ToolInput;

class ToolInputCommandActivity final : public SporadicActivity {
 public:
  ToolInputCommandActivity(StarComponent& owner, const VProperty<std::vector<PoseRPY>>& toolEnd,
                           const VProperty<std::string>& motion, const VProperty<double>& speed,
                           const VProperty<double>& posTol, const VProperty<double>& rotTol)
      : SporadicActivity(owner, "ToolInputCommandActivity"),
        toolEnd_(toolEnd),
        motion_(motion),
        speed_(speed),
        posTol_(posTol),
        rotTol_(rotTol) {
    registerSubscriber(status_, [](VariantActivity* va) {
      static_cast<ToolInputCommandActivity*>(va)->onStatus();
    });
    registerPublisher(command_);
  }
  std::function<void(bool, std::string)> done;

 protected:
  Status setup() override {
    next_ = 0;
    results_ = nlohmann::json::array();
    allReached_ = true;
    maxDeviation_ = duration_ = 0;
    firstError_.clear();
    return Status::Ok();
  }

 private:
  void send() {
    const PoseRPY& p = toolEnd_()[next_];
    ToolMotionCommand cmd;
    cmd.id = ++lastId_;
    cmd.target = Transform3D::fromPose(p);
    cmd.motion =
        motion_() == "JOINT" ? ToolMotionCommand::Motion::Joint : ToolMotionCommand::Motion::Linear;
    cmd.speed_scale = speed_();
    logger()->info("goal {} of {}: {} to x={} y={} z={} roll={} pitch={} yaw={}", next_ + 1,
                   toolEnd_().size(), motion_(), p.x, p.y, p.z, p.roll, p.pitch, p.yaw);
    ++next_;
    waiting_ = cmd.id;
    command_.write(cmd);
  }

  void onStatus() {
    ArmStatus s;
    while (status_.read(s) == ReadResult::NewData) {
      // The first status that is not Moving says the driver is ready (over ROS it may be a
      // latched Done or Error of an earlier client): first goal.
      if (s.state != ArmStatus::State::Moving && waiting_ == 0 && next_ == 0) {
        send();
        continue;
      }
      if (waiting_ == 0 || s.command_id != waiting_) continue;
      if (s.state == ArmStatus::State::Done || s.state == ArmStatus::State::Error) finishGoal(s);
    }
  }

  void finishGoal(const ArmStatus& s) {
    const Transform3D goal = Transform3D::fromPose(toolEnd_()[next_ - 1]);
    nlohmann::json r;
    r["goal"] = next_;
    if (s.state == ArmStatus::State::Done) {
      const double pe = positionDistance(s.tcp, goal), re = rotationDistance(s.tcp, goal);
      const bool reached = pe <= posTol_() && re <= rotTol_();
      r["goal_reached"] = reached;
      r["final_position_error_m"] = pe;
      r["final_orientation_error_rad"] = re;
      r["max_path_deviation_m"] = s.max_path_deviation_m;
      r["duration_s"] = s.duration_s;
      allReached_ = allReached_ && reached;
      maxDeviation_ = std::max(maxDeviation_, s.max_path_deviation_m);
      duration_ += s.duration_s;
      lastErrors_ = {pe, re};
      logger()->info(
          "goal {} {}: position error {:.3f} mm, orientation error {:.5f} rad, "
          "deviation from the line {:.3f} mm, {:.2f} s",
          next_, reached ? "reached" : "NOT reached", pe * 1000, re, s.max_path_deviation_m * 1000,
          s.duration_s);
    } else {
      r["goal_reached"] = false;
      r["error"] = s.reason;
      if (firstError_.empty()) firstError_ = "goal " + std::to_string(next_) + ": " + s.reason;
      allReached_ = false;
      logger()->error("goal {} failed: {}", next_, s.reason);
    }
    finalJoints_ = s.joints;
    r["final_joints"] = s.joints;
    results_.push_back(r);
    waiting_ = 0;
    if (next_ < toolEnd_().size()) {
      send();
      return;
    }
    nlohmann::json out;
    out["goal_reached"] = allReached_;
    out["final_position_error_m"] = lastErrors_[0];
    out["final_orientation_error_rad"] = lastErrors_[1];
    out["max_path_deviation_m"] = maxDeviation_;
    out["duration_s"] = duration_;
    out["final_joints"] = finalJoints_;
    if (!firstError_.empty()) out["error"] = firstError_;
    if (results_.size() > 1) out["goals"] = results_;
    done(allReached_, out.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }

  const VProperty<std::vector<PoseRPY>>& toolEnd_;
  const VProperty<std::string>& motion_;
  const VProperty<double>& speed_;
  const VProperty<double>& posTol_;
  const VProperty<double>& rotTol_;
  VSubscriber<ArmStatus> status_{"arm_status", Semantics::queue(64)};
  VPublisher<ToolMotionCommand> command_{"tool_command"};
  size_t next_ = 0;
  uint64_t lastId_ = 0, waiting_ = 0;
  nlohmann::json results_;
  bool allReached_ = true;
  double maxDeviation_ = 0, duration_ = 0;
  std::array<double, 2> lastErrors_{NAN, NAN};
  std::vector<double> finalJoints_;
  std::string firstError_;
};

class ToolInput final : public StarComponent {
 public:
  ToolInput() {
    registerProperty(toolEnd_);
    registerProperty(motion_);
    registerProperty(speed_);
    registerProperty(positionTolerance_);
    registerProperty(orientationTolerance_);
    activity_.done = [this](bool ok, std::string result) { deploymentDone(ok, std::move(result)); };
  }

 private:
  VProperty<std::vector<PoseRPY>> toolEnd_{
      "ToolEnd",
      {PoseRPY{0.30, 0.20, 0.25, M_PI, 0, M_PI}},
      "m, rad",
      "goal poses of the tool, \"x y z roll pitch yaw\" in the base frame; several separated by "
      "';' are reached one after the other",
      valid::notEmpty()};
  VProperty<std::string> motion_{"MotionType", "LINEAR", "",
                                 "LINEAR (straight line) or JOINT (joint-space move)",
                                 valid::oneOf({"LINEAR", "JOINT"})};
  VProperty<double> speed_{"SpeedScale", 1.0, "", "fraction of the speed limits, in (0, 1]",
                           valid::inRange(0.01, 1.0)};
  VProperty<double> positionTolerance_{"GoalPositionTolerance", 0.001, "m",
                                       "a goal is reached within this distance",
                                       valid::inRange(1e-7, 0.1)};
  VProperty<double> orientationTolerance_{"GoalOrientationTolerance", 0.01, "rad",
                                          "and within this orientation error",
                                          valid::inRange(1e-7, 1.0)};
  ToolInputCommandActivity activity_{*this,  toolEnd_,           motion_,
                                     speed_, positionTolerance_, orientationTolerance_};
};

}  // namespace star::tool_input

STAR_EXPORT_COMPONENT(star::tool_input::ToolInput)
