// ToolInput: sends the goal poses of its ToolEnd property, one after the other, as
// ToolMotionCommands, and reports the outcome; then it tells the deployment it is done.
// It never waits without a bound: a driver that never says it is ready, never answers a goal,
// or stops reporting progress mid-motion ends the run with result "timeout" and the reason.
#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>

#include "star/Component.hpp"
#include "star/manipulation_msgs/ArmStatus.hpp"
#include "star/manipulation_msgs/ToolMotionCommand.hpp"

namespace star::tool_input {

using manipulation_msgs::ArmStatus;
using manipulation_msgs::ToolMotionCommand;

struct ToolInputProperties {
  const VProperty<std::vector<PoseRPY>>& toolEnd;
  const VProperty<std::string>& motion;
  const VProperty<double>& speed;
  const VProperty<double>& posTol;
  const VProperty<double>& rotTol;
  const VProperty<double>& driverTimeout;
  const VProperty<double>& goalMargin;
};

class ToolInputCommandActivity final : public SporadicActivity {
 public:
  ToolInputCommandActivity(StarComponent& owner, ToolInputProperties p)
      : SporadicActivity(owner, "ToolInputCommandActivity"), p_(p) {
    registerSubscriber(status_, [](VariantActivity* va) {
      static_cast<ToolInputCommandActivity*>(va)->onStatus();
    });
    registerPublisher(command_);
  }
  std::function<void(bool, std::string)> done;
  std::function<void(std::string)> timedOut;

  // The goals so far, however the run ended. Called after the thread has ended.
  void addResultFields(nlohmann::json& out) const {
    nlohmann::json goals = results_;
    size_t reached = 0;
    for (const auto& g : results_) reached += g.value("goal_reached", false) ? 1 : 0;
    std::string firstError = firstError_;
    if (waiting_ != 0) {  // the run ended while this goal was under way
      const std::string why = "unfinished: the run ended before the driver answered";
      goals.push_back({{"goal", next_}, {"goal_reached", false}, {"error", why}});
      if (firstError.empty()) firstError = "goal " + std::to_string(next_) + ": " + why;
    }
    const size_t total = p_.toolEnd().size();
    out["goal_reached"] = reached == total;
    out["goals_reached"] = reached;
    out["goals_total"] = total;
    out["final_position_error_m"] = lastErrors_[0];  // of the last goal that ended (NaN: null)
    out["final_orientation_error_rad"] = lastErrors_[1];
    out["max_path_deviation_m"] = maxDeviation_;
    out["planned_max_path_deviation_m"] = maxPlannedDeviation_;
    out["duration_s"] = duration_;
    out["final_joints"] = finalJoints_;
    if (!firstError.empty()) out["error"] = firstError;
    if (total > 1) out["goals"] = goals;
  }

 protected:
  Status startHook() override {
    next_ = 0;
    waiting_ = 0;
    heardFromDriver_ = finished_ = false;
    results_ = nlohmann::json::array();
    maxDeviation_ = maxPlannedDeviation_ = duration_ = 0;
    lastErrors_ = {NAN, NAN};
    finalJoints_.clear();
    firstError_.clear();
    // In process every port is connected before anything starts: no subscriber now means that
    // no component of this deployment takes the goals, and none ever will.
    if (command_.transport() == "inprocess" && command_.subscriberCount() == 0)
      return Status::Failure("nothing subscribes to topic '" + command_.topic() +
                             "' (port tool_command, transport inprocess): no component of this "
                             "deployment takes the goals");
    warnOfDegrees();
    waitForDriver();
    return Status::Ok();
  }

 private:
  enum class Phase { WaitingForDriver, WaitingForSubscriber, WaitingForAnswer, Moving };

  // ToolEnd's angles are radians; 180 reads as 180 rad, which wraps to a real orientation and
  // would be driven to without a word. An angle beyond 2 pi is said to be one (as star-kinematics
  // fk says of joints).
  void warnOfDegrees() {
    for (size_t i = 0; i < p_.toolEnd().size(); ++i) {
      const PoseRPY& g = p_.toolEnd()[i];
      if (std::fabs(g.roll) > 2 * M_PI || std::fabs(g.pitch) > 2 * M_PI ||
          std::fabs(g.yaw) > 2 * M_PI)
        logger()->warn(
            "ToolEnd goal {}: roll {} pitch {} yaw {} rad: angles beyond 2 pi, degrees given "
            "where radians are expected?",
            i + 1, g.roll, g.pitch, g.yaw);
    }
  }

  // The driver's first status says it is ready; until then, at most DriverTimeout.
  void waitForDriver() {
    connectDeadline_ = toSeconds(clock().now()) + p_.driverTimeout();
    startTimer(fromSeconds(p_.driverTimeout()), [](VariantActivity* va) {
      static_cast<ToolInputCommandActivity*>(va)->onTimeout();
    });
    phase_ = Phase::WaitingForDriver;
  }
  // Over another transport than inprocess, the driver's subscription to tool_command connects
  // some time after its publishers (its first status may come first): a goal published before
  // that reaches nobody. So the first goal waits for a subscriber, polling, until DriverTimeout
  // from the start. (Another node subscribed to tool_command, e.g. a view, counts as well.)
  void sendFirstGoalOnceSubscribed() {
    if (command_.subscriberCount() > 0) {
      send();
      return;
    }
    phase_ = Phase::WaitingForSubscriber;  // the timeout's message says what it waited for
    if (toSeconds(clock().now()) >= connectDeadline_) {
      onTimeout();
      return;
    }
    startTimer(fromSeconds(0.01), [](VariantActivity* va) {
      static_cast<ToolInputCommandActivity*>(va)->sendFirstGoalOnceSubscribed();
    });
  }
  // After a goal is sent, its first answer (progress or the end) within DriverTimeout; after
  // each progress status, the end within the rest of the planned duration plus the margin.
  void restartGoalTimer(double seconds, Phase phase) {
    startTimer(fromSeconds(seconds), [](VariantActivity* va) {
      static_cast<ToolInputCommandActivity*>(va)->onTimeout();
    });
    phase_ = phase;
  }

  std::string listeners() const {
    const size_t n = command_.subscriberCount();
    std::ostringstream os;
    if (n == 0)
      os << "nothing subscribes to topic '" << command_.topic() << "' (transport "
         << command_.transport() << "): is the driver running?";
    else
      os << n << " subscriber(s) on topic '" << command_.topic() << "' (transport "
         << command_.transport() << ")";
    return os.str();
  }

  void onTimeout() {
    std::ostringstream os;
    switch (phase_) {
      case Phase::WaitingForDriver:
        os << "no status from the driver on topic '" << status_.topic() << "' (transport "
           << status_.transport() << ") within " << p_.driverTimeout() << " s (DriverTimeout); "
           << listeners();
        break;
      case Phase::WaitingForSubscriber:
        os << "the driver's status came on topic '" << status_.topic() << "', but " << listeners()
           << " (within " << p_.driverTimeout() << " s, DriverTimeout)";
        break;
      case Phase::WaitingForAnswer:
        os << "goal " << next_ << ": the driver did not answer within " << p_.driverTimeout()
           << " s (DriverTimeout); " << listeners();
        break;
      case Phase::Moving:
        os << "goal " << next_ << ": no progress or end reported by the driver for " << lastWait_
           << " s, the rest of the planned motion plus GoalTimeoutMargin (" << p_.goalMargin()
           << " s); the driver may have died or hung";
        break;
    }
    const std::string reason = os.str();
    logger()->error("{}", reason);
    finished_ = true;  // nothing more is sent: a late "ready" must not start a goal now
    nlohmann::json r;
    r["goal"] = next_;
    r["goal_reached"] = false;
    r["error"] = reason;
    if (waiting_ != 0) {
      results_.push_back(r);
      if (firstError_.empty()) firstError_ = reason;
      waiting_ = 0;
    } else if (firstError_.empty()) {
      firstError_ = reason;
    }
    timedOut(reason);
  }

  void send() {
    const PoseRPY& p = p_.toolEnd()[next_];
    ToolMotionCommand cmd;
    cmd.id = ++lastId_;
    cmd.target = Transform3D::fromPose(p);
    cmd.motion = p_.motion() == "JOINT" ? ToolMotionCommand::Motion::Joint
                                        : ToolMotionCommand::Motion::Linear;
    cmd.speed_scale = p_.speed();
    cmd.issued_at = toSeconds(clock().now());
    logger()->info("goal {} of {}: {} to x={} y={} z={} roll={} pitch={} yaw={}", next_ + 1,
                   p_.toolEnd().size(), p_.motion(), p.x, p.y, p.z, p.roll, p.pitch, p.yaw);
    ++next_;
    waiting_ = cmd.id;
    restartGoalTimer(p_.driverTimeout(), Phase::WaitingForAnswer);
    command_.write(cmd);
  }

  void onStatus() {
    ArmStatus s;
    while (status_.read(s) == ReadResult::NewData) {
      if (finished_) continue;
      if (!s.joints.empty()) finalJoints_ = s.joints;
      // The first status that is not Moving says the driver is ready (over ROS it may be a
      // latched Done or Error of an earlier client): first goal.
      if (!heardFromDriver_ && s.state != ArmStatus::State::Moving && next_ == 0) {
        heardFromDriver_ = true;
        cancelTimer();
        sendFirstGoalOnceSubscribed();
        continue;
      }
      if (waiting_ == 0 || s.command_id != waiting_) continue;
      // Deviations so far (a goal that never ends still reports how it went).
      maxPlannedDeviation_ = std::max(maxPlannedDeviation_, s.planned_max_path_deviation_m);
      maxDeviation_ = std::max(maxDeviation_, s.max_path_deviation_m);
      // Idle for the goal itself: a stop ended it (or cancelled it before it moved).
      if (s.state == ArmStatus::State::Done || s.state == ArmStatus::State::Error ||
          s.state == ArmStatus::State::Idle) {
        finishGoal(s);
      } else if (s.state == ArmStatus::State::Moving) {
        // Progress: the end is due after the rest of the planned duration (and the settling).
        const double rest = std::max(0.0, s.planned_duration_s - s.duration_s);
        lastWait_ = rest + p_.goalMargin();
        restartGoalTimer(lastWait_, Phase::Moving);
      }
    }
  }

  void finishGoal(const ArmStatus& s) {
    cancelTimer();
    const Transform3D goal = Transform3D::fromPose(p_.toolEnd()[next_ - 1]);
    nlohmann::json r;
    r["goal"] = next_;
    if (s.state == ArmStatus::State::Done) {
      const double pe = positionDistance(s.tcp, goal), re = rotationDistance(s.tcp, goal);
      const bool reached = pe <= p_.posTol() && re <= p_.rotTol();
      r["goal_reached"] = reached;
      r["final_position_error_m"] = pe;
      r["final_orientation_error_rad"] = re;
      r["max_path_deviation_m"] = s.max_path_deviation_m;
      r["planned_max_path_deviation_m"] = s.planned_max_path_deviation_m;
      r["duration_s"] = s.duration_s;
      duration_ += s.duration_s;
      lastErrors_ = {pe, re};
      logger()->info(
          "goal {} {}: position error {:.3f} mm, orientation error {:.5f} rad, "
          "deviation from the line {:.3f} mm (planned {:.3f} mm), {:.2f} s",
          next_, reached ? "reached" : "NOT reached", pe * 1000, re, s.max_path_deviation_m * 1000,
          s.planned_max_path_deviation_m * 1000, s.duration_s);
      if (!reached && firstError_.empty())
        firstError_ = "goal " + std::to_string(next_) + ": ended outside the goal tolerance";
    } else {
      r["goal_reached"] = false;
      r["error"] = s.reason;
      if (firstError_.empty()) firstError_ = "goal " + std::to_string(next_) + ": " + s.reason;
      logger()->error("goal {} failed: {}", next_, s.reason);
    }
    r["final_joints"] = s.joints;
    results_.push_back(r);
    waiting_ = 0;
    if (next_ < p_.toolEnd().size()) {
      send();
      return;
    }
    size_t reached = 0;
    for (const auto& g : results_) reached += g.value("goal_reached", false) ? 1 : 0;
    const bool all = reached == results_.size();
    finished_ = true;
    done(all, all ? "every goal reached (" + std::to_string(reached) + ")"
                  : std::to_string(reached) + " of " + std::to_string(results_.size()) +
                        " goals reached; " + firstError_);
  }

  ToolInputProperties p_;
  VSubscriber<ArmStatus> status_{"arm_status", Semantics::queue(64)};
  VPublisher<ToolMotionCommand> command_{"tool_command"};
  Phase phase_ = Phase::WaitingForDriver;
  bool heardFromDriver_ = false, finished_ = false;
  size_t next_ = 0;
  uint64_t lastId_ = 0, waiting_ = 0;
  double connectDeadline_ = 0;  // s on the clock: the first goal's subscriber by then
  double lastWait_ = 0;
  nlohmann::json results_ = nlohmann::json::array();
  double maxDeviation_ = 0, maxPlannedDeviation_ = 0, duration_ = 0;
  std::array<double, 2> lastErrors_{NAN, NAN};
  std::vector<double> finalJoints_;
  std::string firstError_;
};

class ToolInput final : public StarComponent {
 public:
  ToolInput() {
    registerProperty(toolEnd_, motion_, speed_, positionTolerance_, orientationTolerance_,
                     driverTimeout_, goalMargin_);
    activity_.done = [this](bool ok, std::string reason) { deploymentDone(ok, std::move(reason)); };
    activity_.timedOut = [this](std::string reason) { deploymentTimeout(std::move(reason)); };
  }
  void addResultFields(nlohmann::json& fields) override { activity_.addResultFields(fields); }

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
  VProperty<double> speed_{"SpeedScale", 1.0, "", "fraction of the speed limits, in [0.01, 1]",
                           valid::inRange(manipulation_msgs::kMinSpeedScale, 1.0)};
  VProperty<double> positionTolerance_{"GoalPositionTolerance", 0.001, "m",
                                       "a goal is reached within this distance",
                                       valid::inRange(1e-7, 0.1)};
  VProperty<double> orientationTolerance_{"GoalOrientationTolerance", 0.01, "rad",
                                          "and within this orientation error",
                                          valid::inRange(1e-7, 1.0)};
  VProperty<double> driverTimeout_{
      "DriverTimeout", 10.0, "s",
      "longest wait for the driver's first status, and for its first answer to each goal "
      "(planning included); then the run ends with result timeout",
      valid::inRange(0.01, 3600.0)};
  VProperty<double> goalMargin_{
      "GoalTimeoutMargin", 5.0, "s",
      "after each progress status of a goal, its end is awaited for the rest of the planned "
      "duration plus this margin (it covers the driver's settling, SettleTimeout); then the run "
      "ends with result timeout",
      valid::inRange(0.01, 3600.0)};
  ToolInputCommandActivity activity_{
      *this, ToolInputProperties{toolEnd_, motion_, speed_, positionTolerance_,
                                 orientationTolerance_, driverTimeout_, goalMargin_}};
};

}  // namespace star::tool_input

STAR_EXPORT_COMPONENT(star::tool_input::ToolInput)
