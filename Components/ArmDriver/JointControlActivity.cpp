// A `// guard: <name>` line marks each safety check for scripts/mutation-test.sh, which
// disables them one by one and requires the safety tests to fail (docs/testing.md).
#include "JointControlActivity.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace star::arm_driver {

JointControlActivity::JointControlActivity(StarComponent& owner)
    : PeriodicActivity(owner, "JointControlActivity", 0.01) {
  registerProperty(startTolerance_);
  registerProperty(trackingTolerance_);
  registerProperty(settleTolerance_);
  registerProperty(settleVelocity_);
  registerProperty(settleTimeout_);
  registerProperty(progressInterval_);
  registerFunctionality(arm_);
  registerFunctionality(kinematics_);
  registerFunctionality(collision_);
  registerSubscriber(trajectoryIn_);
  registerPublisher(jointState_);
  registerPublisher(jointCommand_);
  registerPublisher(status_);
}

Status JointControlActivity::setup() {
  const ArmKinematicsInterface& k = kinematics_.get();
  const ArmResult r = arm_->connect(ArmDescription{k.jointNames(), k.limits()});
  if (!r.ok()) return Status::Failure("arm connect: " + r.message);
  const size_t n = k.jointCount();
  setpoint_.assign(n, 0.0);
  setpointVelocity_.assign(n, 0.0);
  lastSetpoint_.assign(n, 0.0);
  command_.names = k.jointNames();
  measured_.positions.reserve(n);
  executing_ = haveLastSetpoint_ = haveLastCycle_ = false;
  return Status::Ok();
}

Status JointControlActivity::quit() {
  // Every way out stops the arm, whatever it was doing.
  // guard: stop-at-quit
  if (arm_) arm_->stop();
  return Status::Ok();
}

Status JointControlActivity::abort(const std::string& reason) {
  // Braking starts here, before the error is reported and the other activities are stopped.
  // guard: stop-on-fault
  if (arm_) arm_->stop();
  if (executing_) motionsFailed_.fetch_add(1);
  executing_ = false;
  publishStatus(manipulation_msgs::ArmStatus::State::Error, reason);
  return Status::Failure(reason);
}

void JointControlActivity::publishStatus(manipulation_msgs::ArmStatus::State state,
                                         const std::string& reason) {
  statusMsg_.state = state;
  statusMsg_.command_id = running_.command_id;
  statusMsg_.tcp = tcp_;
  statusMsg_.joints = measured_.positions;
  statusMsg_.max_path_deviation_m = maxDeviation_;
  statusMsg_.planned_max_path_deviation_m = plannedDeviation_;
  statusMsg_.distance_to_goal_m = executing_ || state == manipulation_msgs::ArmStatus::State::Done
                                      ? positionDistance(tcp_, lineEnd_)
                                      : 0.0;
  statusMsg_.reason = reason;
  status_.write(statusMsg_);
}

std::string JointControlActivity::check(const manipulation_msgs::JointTrajectory& t) const {
  const ArmKinematicsInterface& k = kinematics_.get();
  const size_t n = k.jointCount();
  // guard: trajectory-empty
  if (t.points.empty()) return "trajectory has no point";
  // guard: trajectory-names
  if (t.joint_names != k.jointNames()) return "trajectory's joint names are not the arm's";
  double last = -1;
  for (size_t i = 0; i < t.points.size(); ++i) {
    const auto& p = t.points[i];
    std::ostringstream os;
    os << "trajectory point " << i + 1 << " of " << t.points.size() << ": ";
    // guard: trajectory-sizes
    if (p.positions.size() != n || p.velocities.size() != n)
      return os.str() + "wrong number of joint values";
    // guard: trajectory-times
    if (!std::isfinite(p.time_from_start) || p.time_from_start <= last)
      return os.str() + "time_from_start does not increase";
    last = p.time_from_start;
    for (size_t j = 0; j < n; ++j) {
      // guard: trajectory-finite
      if (!std::isfinite(p.positions[j]) || !std::isfinite(p.velocities[j]))
        return os.str() + "not finite";
      // guard: trajectory-limits
      if (p.positions[j] < k.limits().lower[j] || p.positions[j] > k.limits().upper[j]) {
        os << "joint " << j + 1 << " = " << p.positions[j] << " rad is outside its limits";
        return os.str();
      }
    }
  }
  for (size_t j = 0; j < n; ++j) {
    const double off = std::fabs(t.points.front().positions[j] - measured_.positions[j]);
    // guard: start-tolerance
    if (off > startTolerance_()) {
      std::ostringstream os;
      os << "trajectory starts " << off << " rad from the arm's joint " << j + 1
         << " (StartTolerance " << startTolerance_() << ")";
      return os.str();
    }
  }
  // Last: what it accepts becomes the running trajectory's collision state.
  // guard: trajectory-collision
  if (std::string c = collisionGuard_.accept(k, collision_.get(), t, &logger()); !c.empty())
    return c;
  return {};
}

void JointControlActivity::sample(double t) {
  const auto& pts = running_.points;
  while (segment_ + 1 < pts.size() && pts[segment_ + 1].time_from_start <= t) ++segment_;
  if (segment_ + 1 >= pts.size()) {
    setpoint_ = pts.back().positions;
    std::fill(setpointVelocity_.begin(), setpointVelocity_.end(), 0.0);
    return;
  }
  // Cubic Hermite between the two points, from their positions and velocities: position and
  // velocity agree (a straight segment with interpolated velocities would not, and a drive
  // tracking both would be asked for an acceleration jump at every point, worst where points
  // are far apart in time: at the start and end of a motion).
  const auto& a = pts[segment_];
  const auto& b = pts[segment_ + 1];
  const double h = b.time_from_start - a.time_from_start;
  const double s = std::clamp((t - a.time_from_start) / h, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  for (size_t j = 0; j < setpoint_.size(); ++j) {
    const double p0 = a.positions[j], v0 = a.velocities[j];
    const double p1 = b.positions[j], v1 = b.velocities[j];
    setpoint_[j] = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * h * v0 +
                   (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * h * v1;
    setpointVelocity_[j] = (6 * s2 - 6 * s) / h * p0 + (3 * s2 - 4 * s + 1) * v0 +
                           (-6 * s2 + 6 * s) / h * p1 + (3 * s2 - 2 * s) * v1;
  }
}

Status JointControlActivity::task() {
  using State = manipulation_msgs::ArmStatus::State;
  ArmKinematicsInterface& k = kinematics_.get();
  const JointLimits& lim = k.limits();
  // guard: read-fails
  if (ArmResult r = arm_->readJointState(measured_); !r.ok())
    return abort(std::string("reading the arm failed (") + toString(r.code) + "): " + r.message);
  // guard: joint-count
  if (measured_.positions.size() != k.jointCount())
    return abort("the arm reported " + std::to_string(measured_.positions.size()) +
                 " joints, the kinematics has " + std::to_string(k.jointCount()));
  jointState_.write(measured_);
  k.computeDirectKinematics(measured_.positions, tcp_);
  const Time now = clock().now();
  // Late cycles never make setpoints jump: the time base advances by at most one period.
  const double period_s = toSeconds(period());
  const double sinceLast = haveLastCycle_ ? toSeconds(now - lastCycle_) : period_s;
  lastCycle_ = now;
  haveLastCycle_ = true;
  if (sinceLast > 1.25 * period_s) {
    lateCycles_.fetch_add(1);
    if (executing_) ++lateThisMotion_;
  }
  if (executing_) trajectoryTime_ += std::min(sinceLast, period_s);

  if (cycles() == 0) publishStatus(State::Idle);

  while (trajectoryIn_.read(incoming_) == ReadResult::NewData) {
    if (std::string bad = check(incoming_); !bad.empty()) {
      // Refused; a running motion goes on.
      statusMsg_.state = State::Error;
      statusMsg_.command_id = incoming_.command_id;
      statusMsg_.reason = "trajectory rejected: " + bad;
      logger()->warn("command {}: {}", incoming_.command_id, statusMsg_.reason);
      status_.write(statusMsg_);
      continue;
    }
    if (executing_)
      logger()->info("command {} replaces command {}", incoming_.command_id, running_.command_id);
    std::swap(running_, incoming_);
    executing_ = true;
    haveLastSetpoint_ = false;  // the new trajectory starts at the measured joints
    trajectoryTime_ = 0;
    lateThisMotion_ = 0;
    segment_ = 0;
    lastProgress_ = -1;
    maxDeviation_ = plannedDeviation_ = 0;
    statusMsg_.planned_duration_s = running_.duration();
    k.computeDirectKinematics(running_.points.front().positions, lineStart_);
    k.computeDirectKinematics(running_.points.back().positions, lineEnd_);
    logger()->info("command {}: {} points, {:.2f} s", running_.command_id, running_.points.size(),
                   running_.duration());
    if (arm_->takesWholeTrajectories())
      // guard: trajectory-refused
      if (ArmResult r = arm_->sendTrajectory(running_); !r.ok())
        return abort(std::string("the arm refused the trajectory (") + toString(r.code) +
                     "): " + r.message);
  }
  if (!executing_) return Status::Ok();

  if (running_.straight_line)
    maxDeviation_ = std::max(maxDeviation_, distanceToSegment(tcp_, lineStart_, lineEnd_));
  // Each setpoint is where the arm should be one period from now: a position-streaming arm
  // gets there by the time the next setpoint comes.
  const double t = trajectoryTime_;
  const double duration = running_.duration();
  const double dt = period_s;
  sample(std::min(t + dt, duration));

  // The safety checks: nothing outside the limits, too fast, or far from where the arm is.
  for (size_t j = 0; j < setpoint_.size(); ++j) {
    std::ostringstream os;
    os << "setpoint for joint " << j + 1 << " at t=" << t << " s: ";
    // guard: setpoint-limits
    if (setpoint_[j] < lim.lower[j] || setpoint_[j] > lim.upper[j])
      return abort(os.str() + "outside the joint limits");
    // guard: setpoint-velocity
    if (std::fabs(setpointVelocity_[j]) > lim.maxVelocity[j] * 1.001)
      return abort(os.str() + "velocity above the joint's limit");
    // guard: setpoint-step
    if (haveLastSetpoint_ &&
        std::fabs(setpoint_[j] - lastSetpoint_[j]) > lim.maxVelocity[j] * dt * 1.05 + 1e-9) {
      os << "step of " << std::fabs(setpoint_[j] - lastSetpoint_[j]) << " rad in one period";
      return abort(os.str() + " exceeds the speed limit");
    }
    // guard: tracking-tolerance
    if (std::fabs(setpoint_[j] - measured_.positions[j]) > trackingTolerance_()) {
      os << std::fabs(setpoint_[j] - measured_.positions[j]) << " rad from the measured joint";
      return abort(os.str() + " (TrackingTolerance)");
    }
  }
  // guard: setpoint-collision
  if (std::string c = collisionGuard_.check(collision_.get(), setpoint_); !c.empty())
    return abort(c);
  // An arm that took the whole trajectory is only watched; the others get the setpoint.
  if (!arm_->takesWholeTrajectories())
    // guard: setpoint-refused
    if (ArmResult r = arm_->sendJointSetpoint(setpoint_, setpointVelocity_); !r.ok())
      return abort(std::string("the arm refused the setpoint (") + toString(r.code) +
                   "): " + r.message);
  if (running_.straight_line) {  // the planned deviation, as sent
    k.computeDirectKinematics(setpoint_, setpointTcp_);
    plannedDeviation_ =
        std::max(plannedDeviation_, distanceToSegment(setpointTcp_, lineStart_, lineEnd_));
  }
  lastSetpoint_ = setpoint_;
  haveLastSetpoint_ = true;
  command_.stamp = toSeconds(now);
  command_.positions = setpoint_;
  command_.velocities = setpointVelocity_;
  jointCommand_.write(command_);

  statusMsg_.waypoint = segment_ + 1;
  statusMsg_.waypoints = running_.points.size();
  statusMsg_.progress = duration > 0 ? std::min(1.0, t / duration) : 1.0;
  statusMsg_.duration_s = std::min(t, duration);
  if (t + dt < duration) {
    if (lastProgress_ < 0 || t - lastProgress_ >= progressInterval_()) {
      lastProgress_ = t;
      const auto& p = tcp_.position();
      logger()->info(
          "command {}: waypoint {} of {}, tcp ({:.4f}, {:.4f}, {:.4f}) m, {:.1f} mm to the goal",
          running_.command_id, segment_ + 1, running_.points.size(), p[0], p[1], p[2],
          1000 * positionDistance(tcp_, lineEnd_));
      publishStatus(State::Moving);
    }
    return Status::Ok();
  }
  // The trajectory has ended: done once the arm has settled on the last point.
  double worst = 0, fastest = 0;
  for (size_t j = 0; j < setpoint_.size(); ++j) {
    worst = std::max(worst, std::fabs(measured_.positions[j] - setpoint_[j]));
    fastest = std::max(fastest, std::fabs(measured_.velocities[j]));
  }
  if (worst <= settleTolerance_() && fastest <= settleVelocity_()) {
    executing_ = false;
    motionsDone_.fetch_add(1);
    statusMsg_.duration_s = t;
    publishStatus(State::Done);
    const auto& p = tcp_.position();
    logger()->info("command {}: done in {:.2f} s, tcp ({:.4f}, {:.4f}, {:.4f}) m{}",
                   running_.command_id, t, p[0], p[1], p[2],
                   lateThisMotion_ ? " (" + std::to_string(lateThisMotion_) +
                                         " late cycles: the time base was held)"
                                   : std::string());
    haveLastSetpoint_ = false;
    publishStatus(State::Idle);
    return Status::Ok();
  }
  // guard: settle-timeout
  if (t - duration > settleTimeout_()) {
    std::ostringstream os;
    os << "the arm did not settle within " << settleTimeout_() << " s after the trajectory (off by "
       << worst << " rad)";
    return abort(os.str());
  }
  return Status::Ok();
}

}  // namespace star::arm_driver
