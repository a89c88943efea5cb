// `// guard: <name>` lines: see JointControlActivity.cpp.
#include "ToolControlActivity.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "star/planning/CollisionCheck.hpp"
#include "star/planning/JointPath.hpp"
#include "star/trajectory/Sampling.hpp"

namespace star::arm_driver {

ToolControlActivity::ToolControlActivity(StarComponent& owner)
    : SporadicActivity(owner, "ToolControlActivity") {
  registerProperty(staleAfter_, jointMotionStep_, startTolerance_, atTargetPosition_,
                   atTargetOrientation_);
  registerFunctionality(kinematics_, collision_, planner_);
  registerSubscriber(command_, [](VariantActivity* va) {
    static_cast<ToolControlActivity*>(va)->onToolCommand();
  });
  registerSubscriber(jointState_);
  registerPublisher(trajectory_, status_, planned_);
}

Status ToolControlActivity::configureHook() {
  return chainMismatch(kinematics_.get(), collision_.get()).prefixed("functionality Collision");
}

Status ToolControlActivity::readJoints() {
  if (jointState_.read(lastJointState_) != ReadResult::NoData) haveJointState_ = true;
  if (!haveJointState_) return Status::Failure("no joint state received yet");
  const double age = toSeconds(clock().now()) - lastJointState_.stamp;
  // guard: joint-state-stale
  // loosened: age > staleAfter_() => age > 2 * staleAfter_()
  if (age > staleAfter_()) {
    std::ostringstream os;
    os << "the last joint state is " << age << " s old (JointStateTimeout " << staleAfter_()
       << " s)";
    return Status::Failure(os.str());
  }
  const size_t n = kinematics_->jointCount();
  // guard: joint-state-size
  if (lastJointState_.positions.size() != n)
    return Status::Failure("the joint state has " +
                           std::to_string(lastJointState_.positions.size()) +
                           " positions, the arm has " + std::to_string(n));
  return Status::Ok();
}

bool ToolControlActivity::atTarget(const Transform3D& target) const {
  // A joint slower than this counts as still (the driver's default SettleVelocity): a tool
  // passing through the target on another motion is not there.
  constexpr double kStill = 1e-3;  // rad/s
  for (double v : lastJointState_.velocities)
    if (!(std::fabs(v) <= kStill)) return false;
  return positionDistance(here_, target) <= atTargetPosition_() &&
         rotationDistance(here_, target) <= atTargetOrientation_();
}

Status ToolControlActivity::answerAtTarget(const manipulation_msgs::ToolMotionCommand& cmd) {
  std::ostringstream os;
  os << "the tool is already at the target (" << 1000 * positionDistance(here_, cmd.target)
     << " mm, " << rotationDistance(here_, cmd.target) << " rad away; AtTargetPositionTolerance "
     << atTargetPosition_() << " m, AtTargetOrientationTolerance " << atTargetOrientation_()
     << " rad)";
  if (cmd.mode == manipulation_msgs::ToolMotionCommand::Mode::PlanOnly)
    return Status::Failure(os.str() + ": there is no motion to plan");
  logger()->info("command {}: {}: done, nothing moved", cmd.id, os.str());
  manipulation_msgs::ArmStatus status;
  status.state = manipulation_msgs::ArmStatus::State::Done;
  status.command_id = cmd.id;
  status.tcp = here_;
  status.joints = lastJointState_.positions;
  status.progress = 1;
  status.distance_to_goal_m = positionDistance(here_, cmd.target);
  status_.write(status);
  return Status::Ok();
}

Status ToolControlActivity::checkCommand(const manipulation_msgs::ToolMotionCommand& cmd) {
  // guard: target-finite
  if (!cmd.target.isFinite()) return Status::Failure("the target pose is not finite (NaN or inf)");
  // guard: motion-known
  if (!manipulation_msgs::isKnown(cmd.motion))
    return Status::Failure("motion " + std::to_string(int(cmd.motion)) +
                           " is neither LINEAR (0) nor JOINT (1)");
  // guard: speed-scale
  if (!(cmd.speed_scale >= manipulation_msgs::kMinSpeedScale && cmd.speed_scale <= 1)) {
    std::ostringstream os;
    os << "speed_scale " << cmd.speed_scale << " is outside [" << manipulation_msgs::kMinSpeedScale
       << ", 1]";
    return Status::Failure(os.str());
  }
  return Status::Ok();
}

Status ToolControlActivity::planLine(const manipulation_msgs::ToolMotionCommand& cmd,
                                     const std::vector<double>& q,
                                     manipulation_msgs::JointTrajectory& out) {
  ArmKinematicsInterface& k = kinematics_.get();
  const LinearTrajectoryResult r = k.computeLinearTrajectory(here_, cmd.target, out, q);
  if (!r.ok()) {
    std::ostringstream os;
    os << "no straight line to the target: " << toString(r.code) << ": " << r.message << " ("
       << 100 * r.report.completedFraction << "% of the line was feasible)";
    return Status::Failure(os.str());
  }
  // guard: plan-collision
  if (Status c = planning::collisionRefusal(k, collision_.get(), out, nullptr, &logger()); !c)
    return Status::Failure("the straight line to the target is refused: " + c.message());
  out.straight_line = true;
  logger()->info(
      "command {}: line of {:.1f} mm, {} points, {:.2f} s, {} restarts, time scale {:.2f}", cmd.id,
      1000 * positionDistance(here_, cmd.target), out.points.size(),
      r.report.duration_s / cmd.speed_scale, r.report.restarts, r.report.timeScale);
  return Status::Ok();
}

Status ToolControlActivity::planJoint(const manipulation_msgs::ToolMotionCommand& cmd,
                                      const std::vector<double>& q,
                                      manipulation_msgs::JointTrajectory& out) {
  planning::JointPath path;
  // The trajectory is checked whole inside (collisionRefusal), as a line is below.
  const MotionPlanningResult r = planning::planJointMotionAround(
      kinematics_.get(), collision_.get(), planner_.get(), q,
      planning::JointGoal::ofPose(cmd.target), jointMotionStep_(), out, path, &logger());
  if (!r.ok())
    return Status::Failure(std::string("no JOINT motion to the target: ") + toString(r.code) +
                           ": " + r.message);
  out.straight_line = false;
  const MotionPlanningReport& p = r.report;
  logger()->info(
      "command {}: JOINT motion, {} waypoints ({}; {:.1f} ms, {} states, {} collision checks), "
      "{:.2f} s",
      cmd.id, path.waypoints.size(), p.planner, 1000 * p.planningTime_s, p.statesExplored,
      p.collisionChecks, out.duration() / cmd.speed_scale);
  return Status::Ok();
}

Status ToolControlActivity::plan(const manipulation_msgs::ToolMotionCommand& cmd,
                                 manipulation_msgs::JointTrajectory& out, bool& atTarget) {
  ArmKinematicsInterface& k = kinematics_.get();
  if (Status why = readJoints(); !why) return why;
  const std::vector<double>& q = lastJointState_.positions;
  if (Status why = checkCommand(cmd); !why) return why;
  if (auto r = k.computeDirectKinematics(q, here_); !r.ok())
    return Status::Failure("FK: " + r.message);
  // Not a guard (IK and collision refuse it too), but they would not say where the goal is.
  if (Status inside = planning::goalInsideObstacle(collision_.get(), cmd.target); !inside)
    return inside;
  atTarget = this->atTarget(cmd.target);
  if (atTarget) return Status::Ok();
  if (cmd.motion == manipulation_msgs::ToolMotionCommand::Motion::Linear) {
    if (Status why = planLine(cmd, q, out); !why) return why;
  } else if (Status why = planJoint(cmd, q, out); !why) {
    return why;
  }
  // A goal within rounding of the tool plans to points all at time 0, which the driver would
  // refuse later for a reason that says nothing to the user. At rest it was answered above.
  if (out.duration() <= 0)
    return Status::Failure(
        "the plan to the target has no motion (the tool is within rounding of it, but the arm is "
        "not at rest or the AtTarget tolerances are finer than that): nothing to send");
  if (cmd.speed_scale < 1) trajectory::scaleTime(out, cmd.speed_scale);
  out.command_id = cmd.id;
  out.issued_at = cmd.issued_at;
  return Status::Ok();
}

Status ToolControlActivity::planAndPublish(const manipulation_msgs::ToolMotionCommand& cmd) {
  using Mode = manipulation_msgs::ToolMotionCommand::Mode;
  manipulation_msgs::PlannedTrajectory p;
  bool there = false;
  if (Status why = plan(cmd, p.trajectory, there); !why) return why;
  if (there) return answerAtTarget(cmd);
  ArmKinematicsInterface& k = kinematics_.get();
  p.id = cmd.id;
  p.awaiting_execute = cmd.mode == Mode::PlanOnly;
  p.start_joints = lastJointState_.positions;
  p.tcp_path.resize(p.trajectory.points.size());
  for (size_t i = 0; i < p.tcp_path.size(); ++i)
    if (auto r = k.computeDirectKinematics(p.trajectory.points[i].positions, p.tcp_path[i]);
        !r.ok())
      return Status::Failure("FK of plan point " + std::to_string(i + 1) + ": " + r.message);
  planned_.write(p);
  if (p.awaiting_execute) {
    logger()->info("command {}: planned, kept until an execute command names it", cmd.id);
    if (kept_.size() == kKeptPlans) kept_.pop_front();
    kept_.push_back(std::move(p));
  } else {
    trajectory_.write(p.trajectory);
  }
  return Status::Ok();
}

Status ToolControlActivity::executeKeptPlan(uint64_t id, double issuedAt) {
  if (kept_.empty())
    return Status::Failure("no plan is kept (plan it with a plan-only command first)");
  const auto plan =
      std::find_if(kept_.begin(), kept_.end(),
                   [id](const manipulation_msgs::PlannedTrajectory& p) { return p.id == id; });
  if (plan == kept_.end()) {
    std::string ids;
    for (const auto& p : kept_) ids += (ids.empty() ? "" : ", ") + std::to_string(p.id);
    return Status::Failure("no plan " + std::to_string(id) + " is kept (the kept plans are " + ids +
                           ")");
  }
  if (Status why = readJoints(); !why) return why;
  for (size_t j = 0; j < plan->start_joints.size(); ++j) {
    const double moved = std::fabs(lastJointState_.positions[j] - plan->start_joints[j]);
    // guard: execute-start-tolerance
    // loosened: moved > startTolerance_() => moved > 2 * startTolerance_()
    if (moved > startTolerance_()) {
      std::ostringstream os;
      os << "the arm has moved since the plan: joint " << j + 1 << " by " << moved
         << " rad (StartTolerance " << startTolerance_() << " rad); plan again";
      return Status::Failure(os.str());
    }
  }
  logger()->info("command {}: executing the kept plan ({} points, {:.2f} s)", id,
                 plan->trajectory.points.size(), plan->trajectory.duration());
  // It runs for this execute command: a stop issued after the plan but before the execute
  // must not cancel it.
  plan->trajectory.issued_at = issuedAt;
  trajectory_.write(plan->trajectory);
  kept_.erase(plan);  // a plan runs once: the arm is no longer where it started
  return Status::Ok();
}

void ToolControlActivity::refuse(const manipulation_msgs::ToolMotionCommand& cmd,
                                 const std::string& why) {
  logger()->error("command {} ({}): {}; nothing sent to the arm", cmd.id, toString(cmd.mode), why);
  manipulation_msgs::ArmStatus status;
  status.state = manipulation_msgs::ArmStatus::State::Error;
  status.command_id = cmd.id;
  status.joints = lastJointState_.positions;
  status.reason = why;
  status_.write(status);
}

void ToolControlActivity::onToolCommand() {
  using Mode = manipulation_msgs::ToolMotionCommand::Mode;
  manipulation_msgs::ToolMotionCommand cmd;
  if (command_.read(cmd) != ReadResult::NewData) return;
  // An unstamped command counts as issued now: a stop from now on cancels it.
  if (!(cmd.issued_at > 0)) cmd.issued_at = toSeconds(clock().now());
  // guard: mode-known
  if (!manipulation_msgs::isKnown(cmd.mode))
    return refuse(cmd, "mode " + std::to_string(int(cmd.mode)) +
                           " is none of PLAN_AND_EXECUTE (0), PLAN_ONLY (1), EXECUTE (2)");
  if (cmd.mode == Mode::Execute) {
    if (Status why = executeKeptPlan(cmd.id, cmd.issued_at); !why)
      refuse(cmd, "execute refused: " + why.message());
    return;
  }
  logger()->info("command {}: {} to ({:.4f}, {:.4f}, {:.4f}){}", cmd.id, toString(cmd.motion),
                 cmd.target.position()[0], cmd.target.position()[1], cmd.target.position()[2],
                 cmd.mode == Mode::PlanOnly ? ", plan only" : "");
  if (Status why = planAndPublish(cmd); !why) refuse(cmd, why.message());
}

}  // namespace star::arm_driver
