// `// guard: <name>` lines: see JointControlActivity.cpp.
#include "ToolControlActivity.hpp"

#include <cmath>
#include <sstream>

#include "CollisionGuard.hpp"
#include "JointMotion.hpp"

namespace star::arm_driver {

ToolControlActivity::ToolControlActivity(StarComponent& owner)
    : SporadicActivity(owner, "ToolControlActivity") {
  registerProperty(staleAfter_);
  registerProperty(jointMotionStep_);
  registerProperty(limitMargin_);
  registerFunctionality(kinematics_);
  registerFunctionality(collision_);
  registerSubscriber(command_, [](VariantActivity* va) {
    static_cast<ToolControlActivity*>(va)->onToolCommand();
  });
  registerSubscriber(jointState_);
  registerPublisher(trajectory_);
  registerPublisher(status_);
}

Status ToolControlActivity::init() {
  const std::string bad = chainMismatch(kinematics_.get(), collision_.get());
  return bad.empty() ? Status::Ok() : Status::Failure("functionality Collision: " + bad);
}

std::string ToolControlActivity::plan(const manipulation_msgs::ToolMotionCommand& cmd,
                                      manipulation_msgs::JointTrajectory& out) {
  ArmKinematicsInterface& k = kinematics_.get();
  if (jointState_.read(lastJointState_) != ReadResult::NoData) haveJointState_ = true;
  if (!haveJointState_) return "no joint state received yet";
  const double age = toSeconds(clock().now()) - lastJointState_.stamp;
  // guard: joint-state-stale
  if (age > staleAfter_()) {
    std::ostringstream os;
    os << "the last joint state is " << age << " s old (JointStateTimeout " << staleAfter_()
       << " s)";
    return os.str();
  }
  const std::vector<double>& q = lastJointState_.positions;
  // guard: joint-state-size
  if (q.size() != k.jointCount())
    return "the joint state has " + std::to_string(q.size()) + " positions, the arm has " +
           std::to_string(k.jointCount());
  // guard: target-finite
  if (!cmd.target.isFinite()) return "the target pose is not finite (NaN or inf)";
  // guard: speed-scale
  if (!(cmd.speed_scale > 0 && cmd.speed_scale <= 1)) return "speed_scale must be in (0, 1]";

  Transform3D here;
  if (auto r = k.computeDirectKinematics(q, here); !r.ok()) return "FK: " + r.message;
  if (cmd.motion == manipulation_msgs::ToolMotionCommand::Motion::Linear) {
    const LinearTrajectoryResult r = k.computeLinearTrajectory(here, cmd.target, out, q);
    if (!r.ok()) {
      std::ostringstream os;
      os << "no straight line to the target: " << toString(r.status) << ": " << r.message << " ("
         << 100 * r.report.completedFraction << "% of the line was feasible)";
      return os.str();
    }
    // guard: plan-collision
    if (Status c = collisionRefusal(k, collision_.get(), out, nullptr, &logger()); !c)
      return "the straight line to the target is refused: " + c.reason();
    out.straight_line = true;
    logger()->info(
        "command {}: line of {:.1f} mm, {} points, {:.2f} s, {} restarts, time scale {:.2f}",
        cmd.id, 1000 * positionDistance(here, cmd.target), out.points.size(),
        r.report.duration_s / cmd.speed_scale, r.report.restarts, r.report.timeScale);
  } else {
    if (Status why = planJointMotion(k, collision_.get(), q, cmd.target, limitMargin_(),
                                     jointMotionStep_(), out, &logger());
        !why)
      return why.reason();
    out.straight_line = false;
  }
  if (cmd.speed_scale < 1) scaleTime(out, cmd.speed_scale);
  out.command_id = cmd.id;
  return {};
}

void ToolControlActivity::onToolCommand() {
  manipulation_msgs::ToolMotionCommand cmd;
  if (command_.read(cmd) != ReadResult::NewData) return;
  logger()->info("command {}: {} to ({:.4f}, {:.4f}, {:.4f})", cmd.id, toString(cmd.motion),
                 cmd.target.position()[0], cmd.target.position()[1], cmd.target.position()[2]);
  manipulation_msgs::JointTrajectory out;
  const std::string why = plan(cmd, out);
  if (why.empty()) {
    trajectory_.write(out);
    return;
  }
  logger()->error("command {}: {}; nothing sent to the arm", cmd.id, why);
  manipulation_msgs::ArmStatus status;
  status.state = manipulation_msgs::ArmStatus::State::Error;
  status.command_id = cmd.id;
  status.joints = lastJointState_.positions;
  status.reason = why;
  status_.write(status);
}

}  // namespace star::arm_driver
