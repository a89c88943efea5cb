// A `// guard: <name>` line marks each safety check for scripts/mutation-test.sh, which
// disables them one by one and requires the safety tests to fail (docs/testing.md).
#include "JointControlActivity.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace star::arm_driver {

namespace {
// The driver takes the limits as they are: its trajectories' points come from planners that
// keep within them, not from a solver's rounding (which the planners absorb).
constexpr double kNoSlack = 0.0;
// A controlled stop may use the joints' full limits, less what keeps a brake setpoint clear of
// the limit guards' rounding.
constexpr double kBrakeLimitScale = 0.999;

std::string armSays(const ArmResult& r) {
  return std::string("(") + toString(r.code) + "): " + r.message;
}
}  // namespace

JointControlActivity::JointControlActivity(StarComponent& owner)
    : PeriodicActivity(owner, "JointControlActivity", 0.01) {
  registerProperty(startTolerance_);
  registerProperty(trackingTolerance_);
  registerProperty(settleTolerance_);
  registerProperty(settleVelocity_);
  registerProperty(settleTimeout_);
  registerProperty(progressInterval_);
  registerProperty(endOnFault_);
  jogProps_.addTo(properties());
  registerFunctionality(arm_);
  registerFunctionality(kinematics_);
  registerFunctionality(collision_);
  registerSubscriber(trajectoryIn_);
  registerSubscriber(stopIn_);
  registerSubscriber(recoverIn_);
  registerSubscriber(jogIn_);
  registerPublisher(jointState_);
  registerPublisher(jointCommand_);
  registerPublisher(status_);
}

Status JointControlActivity::configureHook() {
  // Settings that contradict each other (a stop beyond its slowing band) are a cfg error, said
  // before anything starts; startHook() would find them only after connecting the arm.
  const double margin = kinematics_.get().limitMargin();
  return jogging::checkJogSettings(jogProps_.settings(toSeconds(period()), margin));
}

Status JointControlActivity::startHook() {
  const ArmKinematicsInterface& k = kinematics_.get();
  const ArmResult r =
      arm_->connect(ArmDescription{k.jointNames(), k.limits(), toSeconds(period())});
  if (!r.ok()) {
    arm_->disconnect();  // a half-made connection (a lease taken) is let go
    return Status::Failure("arm connect: " + r.message);
  }
  // Everything a period touches is sized here, so that the periods allocate nothing.
  const size_t n = k.jointCount();
  for (auto* v : {&setpoint_, &setpointVelocity_, &setpointAcceleration_, &lastSetpoint_,
                  &lastSetpointAcceleration_})
    v->assign(n, 0.0);
  brake_.reserve(n);
  brakeSource_.reserve(64);
  command_.names = k.jointNames();
  command_.positions.assign(n, 0.0);
  command_.velocities.assign(n, 0.0);
  measured_.positions.reserve(n);
  measured_.velocities.reserve(n);
  statusMsg_.joints.reserve(n);
  statusMsg_.reason.reserve(256);
  const double period_s = toSeconds(period());
  if (Status s = jog_.configure(jogProps_.settings(period_s, k.limitMargin()), k.limits(),
                                kinematics_.get(), &collision_.get());
      !s)
    return s;
  latestJog_.velocities.reserve(n);
  jogMsg_.velocities.reserve(n);
  latestJog_.source.reserve(128);
  jogReason_.reserve(256);
  haveJog_ = jogging_ = jogStopped_ = false;
  executing_ = faulted_ = braking_ = haveLastSetpoint_ = haveLastCycle_ = false;
  faultReason_.clear();
  return Status::Ok();
}

Status JointControlActivity::stopHook() {
  // Every way out stops the arm, whatever it was doing, and lets it go.
  // guard: stop-at-quit
  if (arm_) arm_->stop();
  if (arm_) arm_->disconnect();
  return Status::Ok();
}

Status JointControlActivity::updateHook(const Cycle& cycle) {
  cycle_ = cycle;  // the steps below take this cycle's time and period from here
  measuredOk_ = readArm();
  advanceTime();
  if (cycles() == 0 && measuredOk_) publishStatus(State::Idle);
  handleRequests();
  acceptTrajectories();
  readJogs();
  if (executing_)
    stream();
  else
    jog();
  if (faulted_ && endOnFault_()) return Status::Failure(faultReason_);
  return Status::Ok();
}

// --- read: the measured joints, published, and the tool pose from them -------------------

bool JointControlActivity::readArm() {
  ArmKinematicsInterface& k = kinematics_.get();
  // A held fault is not raised again every period; recover() reads again before it clears.
  // guard: read-fails
  if (ArmResult r = arm_->readJointState(measured_); !r.ok()) {
    if (!faulted_) fault("reading the arm failed " + armSays(r));
    return false;
  }
  // guard: joint-count
  if (measured_.positions.size() != k.jointCount()) {
    if (!faulted_)
      fault("the arm reported " + std::to_string(measured_.positions.size()) +
            " joints, the kinematics has " + std::to_string(k.jointCount()));
    return false;
  }
  jointState_.write(measured_);
  if (KinematicsResult r = k.computeDirectKinematics(measured_.positions, tcp_); !r.ok()) {
    if (!faulted_) fault("forward kinematics of the measured joints failed: " + r.message);
    return false;
  }
  return true;
}

void JointControlActivity::advanceTime() {
  // Late cycles never make setpoints jump: the time base advances by at most one period.
  const Time now = cycle_.time;
  const double period_s = toSeconds(cycle_.period);
  const double sinceLast = haveLastCycle_ ? toSeconds(now - previousCycle_) : period_s;
  previousCycle_ = now;
  haveLastCycle_ = true;
  if (sinceLast > 1.25 * period_s) {
    lateCycles_.fetch_add(1);
    if (executing_) ++lateThisMotion_;
  }
  if (executing_) trajectoryTime_ += std::min(sinceLast, period_s);
}

// --- requests: stop and recover ------------------------------------------------------------

void JointControlActivity::handleRequests() {
  stoppedThisCycle_ = false;
  while (stopIn_.read(stopMsg_) == ReadResult::NewData) {
    // A stop counts from when it was issued, so that it also cancels a command issued before it
    // that is still on its way (planned, or crossing a transport), and one period beyond: two
    // requests sent within a period of each other on two connections may arrive in either
    // order, and the stop must win. Never from later than now: a sender whose clock runs ahead
    // must not cancel the commands that come after its stop.
    const double now = toSeconds(cycle_.time);
    const double issued = stopMsg_.issued_at > 0 ? std::min(stopMsg_.issued_at, now) : now;
    stopFence_ = std::max(stopFence_, issued + toSeconds(cycle_.period));
    stoppedThisCycle_ = true;
    stopSource_ = stopMsg_.source;
    stopMotion(stopMsg_.source);
  }
  while (recoverIn_.read(recoverMsg_) == ReadResult::NewData) recover(recoverMsg_.source);
}

bool JointControlActivity::cancelledByStop(const manipulation_msgs::JointTrajectory& t) const {
  // Whatever arrives in the cycle of a stop is cancelled whatever its stamp (the two raced, and
  // the stop wins), and so is a command issued up to one period after the latest stop (the
  // fence). An unstamped one counts as issued now.
  const double issued = t.issued_at > 0 ? t.issued_at : toSeconds(cycle_.time);
  return stoppedThisCycle_ || issued <= stopFence_;
}

void JointControlActivity::stopMotion(const std::string& source) {
  // Stop is not an error: the motion ends, the driver stays ready. A trajectory still moving
  // brakes along its path; otherwise (at rest, settling, no trajectory) the arm's own stop holds
  // it where it is.
  if (jogging_) {  // braked by the jog controller, jerk-limited, until at rest
    if (!jogStopped_) logger()->info("stop requested by {}: the jog brakes", source);
    jogStopped_ = true;
    return;
  }
  const bool moving = executing_ && !faulted_ && haveLastSetpoint_ &&
                      (braking_ || trajectoryTime_ < running_.duration());
  if (moving && braking_) {
    logger()->info("stop requested by {}: already braking (for {})", source, brakeSource_);
    return;
  }
  if (moving && brakeAlongPath(source)) return;
  ArmResult r = ArmResult::success();
  // guard: stop-command
  r = arm_->stop();
  if (!r.ok() && !faulted_) {
    fault("stop requested by " + source + ", but the arm refused it " + armSays(r));
    return;
  }
  logger()->info("stop requested by {}{}", source.empty() ? "(unnamed)" : source,
                 executing_ ? ": motion " + std::to_string(running_.command_id) + " dropped" : "");
  if (executing_) motionsStopped_.fetch_add(1);
  executing_ = braking_ = false;
  haveLastSetpoint_ = false;
  if (!faulted_) publishStatus(State::Idle, "stopped");
}

bool JointControlActivity::brakeAlongPath(const std::string& source) {
  // From where the last setpoint was: one period ahead of the time it was sampled at, which
  // advanceTime() has reached this cycle.
  const double from = std::min(trajectoryTime_, running_.duration());
  const trajectory::BrakeResult b =
      brake_.plan(running_, from, lastSetpointAcceleration_, kinematics_->limits(),
                  kBrakeLimitScale, toSeconds(cycle_.period));
  if (!b.ok()) {
    logger()->warn("stop requested by {}: {} ({}); the arm's own stop instead", source, b.message,
                   trajectory::toString(b.status));
    return false;
  }
  braking_ = true;
  brakeSource_ = source.empty() ? "(unnamed)" : source;
  trajectoryTime_ = 0;
  logger()->info("stop requested by {}: motion {} brakes along its path, at rest in {:.3f} s",
                 brakeSource_, running_.command_id, brake_.duration());
  publishStatus(State::Moving, "stopping");
  return true;
}

void JointControlActivity::recover(const std::string& source) {
  if (!faulted_) {
    logger()->info("recover requested by {}: no fault to recover from", source);
    if (!executing_) publishStatus(State::Idle, "no fault to recover from");
    return;
  }
  const ArmKinematicsInterface& k = kinematics_.get();
  // A dropped or failed session (a robot node that went away) is made again first.
  if (arm_->status() == ArmStatusCode::Disconnected || arm_->status() == ArmStatusCode::Fault)
    if (ArmResult r =
            arm_->connect(ArmDescription{k.jointNames(), k.limits(), toSeconds(period())});
        !r.ok()) {
      publishStatus(State::Error, "recover failed: arm connect " + armSays(r));
      return;
    }
  // The cause is gone when the arm answers again with the arm's joints.
  const std::string before = faultReason_;
  faulted_ = false;
  if (!readArm()) {
    const std::string now = faultReason_;
    faultReason_ = before;  // still the original cause, with what stands in the way now
    publishStatus(State::Error, "recover failed: " + now);
    return;
  }
  logger()->info("recovered (requested by {}) from: {}", source, before);
  haveLastSetpoint_ = false;
  publishStatus(State::Idle, "recovered");
}

// --- accept: received trajectories, checked whole -----------------------------------------

Status JointControlActivity::check(const manipulation_msgs::JointTrajectory& t) const {
  const ArmKinematicsInterface& k = kinematics_.get();
  const size_t n = k.jointCount();
  // guard: trajectory-empty
  if (t.points.empty()) return Status::Failure("trajectory has no point");
  // guard: trajectory-names
  if (t.joint_names != k.jointNames())
    return Status::Failure("trajectory's joint names are not the arm's");
  double last = -1;
  for (size_t i = 0; i < t.points.size(); ++i) {
    const auto& p = t.points[i];
    auto at = [&](const std::string& what) {
      return Status::Failure("trajectory point " + std::to_string(i + 1) + " of " +
                             std::to_string(t.points.size()) + ": " + what);
    };
    // guard: trajectory-sizes
    if (p.velocities.size() != n)
      return at(std::to_string(p.velocities.size()) + " velocities for a " + std::to_string(n) +
                "-joint arm");
    // guard: trajectory-times
    // loosened: p.time_from_start <= last => p.time_from_start < last
    if (!std::isfinite(p.time_from_start) || p.time_from_start <= last)
      return at("time_from_start does not increase");
    last = p.time_from_start;
    for (size_t j = 0; j < n; ++j)
      // guard: trajectory-finite
      if (!std::isfinite(p.velocities[j]))
        return at("velocity of joint " + std::to_string(j + 1) + " is not finite");
    // guard: trajectory-limits
    // loosened: kNoSlack => 0.01
    if (JointLimitCheck c = checkJointLimits(k.limits(), p.positions, kNoSlack); !c.ok())
      return at(describe(c, k.limits()));
  }
  for (size_t j = 0; j < n; ++j) {
    const double off = std::fabs(t.points.front().positions[j] - measured_.positions[j]);
    // guard: start-tolerance
    // loosened: off > startTolerance_() => off > 2 * startTolerance_()
    if (off > startTolerance_()) {
      std::ostringstream os;
      os << "trajectory starts " << off << " rad from the arm's joint " << j + 1
         << " (StartTolerance " << startTolerance_() << ")";
      return Status::Failure(os.str());
    }
  }
  // Last: what it accepts becomes the running trajectory's collision state.
  // guard: trajectory-collision
  if (Status c = collisionGuard_.accept(k, collision_.get(), t, &logger()); !c) return c;
  return Status::Ok();
}

Status JointControlActivity::checkNothingMoves() const {
  // One motion at a time. A trajectory starts at rest where the arm is; replacing one that
  // moves would step every joint's velocity to zero in one period (an unbounded jerk). Settling
  // after the trajectory's end counts as at rest.
  // A jog is a motion too: a trajectory waits until it has stopped (docs/jogging.md).
  // guard: jog-blocks-trajectory
  if (jogging_) {
    std::string now;
    jog_.describe(lastJog_, now);
    return Status::Failure("a jog moves the arm (" + now +
                           "): release it, or wait until it has stopped");
  }
  // guard: one-motion-at-a-time
  // loosened: trajectoryTime_ < running_.duration() => trajectoryTime_ < 0.5 * running_.duration()
  if (executing_ && (braking_ || trajectoryTime_ < running_.duration())) {
    std::ostringstream os;
    os << "command " << running_.command_id << " is " << (braking_ ? "braking to a stop" : "moving")
       << " (" << trajectoryTime_ << " s of "
       << (braking_ ? brake_.duration() : running_.duration())
       << " s): stop it, or wait until it is done";
    return Status::Failure(os.str());
  }
  return Status::Ok();
}

void JointControlActivity::acceptTrajectories() {
  while (trajectoryIn_.read(incoming_) == ReadResult::NewData) {
    // guard: stop-cancels
    if (cancelledByStop(incoming_)) {
      // Not an error: the user asked for it. Idle, as after a stop of a running motion.
      logger()->info("command {}: cancelled by the stop from {} (issued before it or in its cycle)",
                     incoming_.command_id, stopSource_.empty() ? "(unnamed)" : stopSource_);
      motionsStopped_.fetch_add(1);
      answerIncoming(State::Idle, "stopped: the command was cancelled by a stop before it moved");
      continue;
    }
    Status ok = faulted_       ? Status::Failure("the driver holds after a fault (" + faultReason_ +
                                                 "): send recover first")
                : !measuredOk_ ? Status::Failure("the arm's joints are not known this period")
                               : checkNothingMoves();
    if (ok) ok = check(incoming_);
    if (!ok) {
      // Refused; a running motion goes on.
      answerIncoming(State::Error, "trajectory rejected: " + ok.message());
      logger()->warn("command {}: {}", incoming_.command_id, statusMsg_.reason);
      continue;
    }
    start(incoming_);
    if (faulted_) return;
  }
}

void JointControlActivity::answerIncoming(State state, std::string_view reason) {
  // For the trajectory just read, not the running one (publishStatus's): it did not start.
  statusMsg_.state = state;
  statusMsg_.command_id = incoming_.command_id;
  statusMsg_.reason.assign(reason.data(), reason.size());
  status_.write(statusMsg_);
}

void JointControlActivity::start(manipulation_msgs::JointTrajectory& accepted) {
  ArmKinematicsInterface& k = kinematics_.get();
  if (executing_)
    logger()->info("command {} replaces command {}", accepted.command_id, running_.command_id);
  std::swap(running_, accepted);
  executing_ = true;
  braking_ = false;
  haveLastSetpoint_ = false;  // the new trajectory starts at the measured joints, at rest
  std::fill(lastSetpointAcceleration_.begin(), lastSetpointAcceleration_.end(), 0.0);
  trajectoryTime_ = 0;
  lateThisMotion_ = 0;
  sampler_.restart();
  lastProgress_ = -1;
  maxDeviation_ = plannedDeviation_ = 0;
  statusMsg_.planned_duration_s = running_.duration();
  for (auto [q, pose] : {std::pair{&running_.points.front().positions, &lineStart_},
                         std::pair{&running_.points.back().positions, &lineEnd_}})
    if (KinematicsResult r = k.computeDirectKinematics(*q, *pose); !r.ok())
      return fault("forward kinematics of the trajectory's ends failed: " + r.message);
  logger()->info("command {}: {} points, {:.2f} s", running_.command_id, running_.points.size(),
                 running_.duration());
  // guard: trajectory-refused
  if (ArmResult r = arm_->startTrajectory(running_); !r.ok())
    fault("the arm refused the trajectory " + armSays(r));
}

// --- stream: sample, check, send, report --------------------------------------------------

void JointControlActivity::stream() {
  if (!measuredOk_) return;  // a failed read raised the fault already
  if (running_.straight_line)
    maxDeviation_ = std::max(maxDeviation_, distanceToSegment(tcp_, lineStart_, lineEnd_));
  // Each setpoint is where the arm should be one period from now: a position-streaming arm
  // gets there by the time the next setpoint comes.
  const double t = trajectoryTime_;
  const double duration = braking_ ? brake_.duration() : running_.duration();
  const double dt = toSeconds(cycle_.period);
  sampleSetpoint(std::min(t + dt, duration));
  if (!setpointIsSafe(t, dt) || !sendSetpoint()) return;
  report(t, duration);
}

void JointControlActivity::sampleSetpoint(double t) {
  if (braking_)
    brake_.sample(running_, t, setpoint_, setpointVelocity_, setpointAcceleration_);
  else
    sampler_.sample(running_, t, setpoint_, setpointVelocity_, setpointAcceleration_);
}

bool JointControlActivity::setpointIsSafe(double t, double dt) {
  // Nothing outside the limits, too fast, far from where the arm is, or in collision. The
  // checks allocate nothing; only a refusal builds its message.
  const JointLimits& lim = kinematics_->limits();
  auto refuse = [&](size_t j, const std::string& what) {
    std::ostringstream os;
    os << "setpoint for joint " << j + 1 << " at t=" << t << " s: " << what;
    fault(os.str());
    return false;
  };
  // guard: setpoint-limits
  // loosened: kNoSlack => 0.01
  if (JointLimitCheck c = checkJointLimits(lim, setpoint_, kNoSlack); !c.ok())
    return refuse(c.joint, describe(c, lim));
  for (size_t j = 0; j < setpoint_.size(); ++j) {
    // guard: setpoint-velocity
    // loosened: lim.maxVelocity[j] * 1.001 => lim.maxVelocity[j] * 2.002
    if (std::fabs(setpointVelocity_[j]) > lim.maxVelocity[j] * 1.001)
      return refuse(j, "velocity above the joint's limit");
    // Not marked as a guard: with the velocity and acceleration guards no trajectory reaches it
    // (a step past the speed limit in one period needs an acceleration far past its limit at
    // the setpoint before), so no test can show it works. It stays for what a trajectory
    // cannot do: two setpoints of different origins (a motion and its brake) that do not meet.
    const double step = std::fabs(setpoint_[j] - lastSetpoint_[j]);
    if (haveLastSetpoint_ && step > lim.maxVelocity[j] * dt * 1.05 + 1e-9)
      return refuse(
          j, "step of " + std::to_string(step) + " rad in one period exceeds the speed limit");
    // guard: setpoint-acceleration
    // loosened: lim.maxAcceleration[j] * 1.001 => lim.maxAcceleration[j] * 2.002
    if (std::fabs(setpointAcceleration_[j]) > lim.maxAcceleration[j] * 1.001)
      return refuse(j, "acceleration of " + std::to_string(setpointAcceleration_[j]) +
                           " rad/s^2 above the joint's limit");
    // The change of acceleration from the last setpoint (at rest before the first) over one
    // period: the jerk the arm is asked for.
    const double jerk = std::fabs(setpointAcceleration_[j] - lastSetpointAcceleration_[j]) / dt;
    // guard: setpoint-jerk
    // loosened: lim.maxJerk[j] * 1.001 => lim.maxJerk[j] * 2.002
    if (!lim.maxJerk.empty() && jerk > lim.maxJerk[j] * 1.001)
      return refuse(j, "jerk of " + std::to_string(jerk) + " rad/s^3 above the joint's limit");
    const double off = std::fabs(setpoint_[j] - measured_.positions[j]);
    // guard: tracking-tolerance
    // loosened: off > trackingTolerance_() => off > 2 * trackingTolerance_()
    if (off > trackingTolerance_())
      return refuse(j, std::to_string(off) + " rad from the measured joint (TrackingTolerance)");
  }
  // guard: setpoint-collision
  if (Status c = collisionGuard_.check(collision_.get(), setpoint_); !c) {
    fault(c.message());
    return false;
  }
  return true;
}

bool JointControlActivity::sendSetpoint() {
  // guard: setpoint-refused
  if (ArmResult r = arm_->sendJointSetpoint(setpoint_, setpointVelocity_, setpointAcceleration_);
      !r.ok()) {
    fault("the arm refused the setpoint " + armSays(r));
    return false;
  }
  if (executing_ && running_.straight_line) {  // the planned deviation, as sent
    if (KinematicsResult r = kinematics_->computeDirectKinematics(setpoint_, setpointTcp_);
        !r.ok()) {
      fault("forward kinematics of the setpoint failed: " + r.message);
      return false;
    }
    plannedDeviation_ =
        std::max(plannedDeviation_, distanceToSegment(setpointTcp_, lineStart_, lineEnd_));
  }
  lastSetpoint_ = setpoint_;
  lastSetpointAcceleration_ = setpointAcceleration_;
  haveLastSetpoint_ = true;
  command_.stamp = toSeconds(cycle_.time);
  command_.positions = setpoint_;
  command_.velocities = setpointVelocity_;
  jointCommand_.write(command_);
  return true;
}

void JointControlActivity::report(double t, double duration) {
  const double dt = toSeconds(cycle_.period);
  statusMsg_.waypoint = sampler_.segment() + 1;
  statusMsg_.waypoints = running_.points.size();
  statusMsg_.progress = duration > 0 ? std::min(1.0, t / duration) : 1.0;
  statusMsg_.duration_s = std::min(t, duration);
  if (t + dt < duration) {
    if (lastProgress_ < 0 || t - lastProgress_ >= progressInterval_()) {
      lastProgress_ = t;
      const auto& p = tcp_.position();
      logger()->info(
          "command {}: waypoint {} of {}, tcp ({:.4f}, {:.4f}, {:.4f}) m, {:.1f} mm to the goal",
          running_.command_id, sampler_.segment() + 1, running_.points.size(), p[0], p[1], p[2],
          1000 * positionDistance(tcp_, lineEnd_));
      publishStatus(State::Moving, braking_ ? "stopping" : "");
    }
    return;
  }
  // The trajectory has ended: done once the arm has settled on the last point.
  double worst = 0, fastest = 0;
  for (size_t j = 0; j < setpoint_.size(); ++j) {
    worst = std::max(worst, std::fabs(measured_.positions[j] - setpoint_[j]));
    fastest = std::max(fastest, std::fabs(measured_.velocities[j]));
  }
  if (worst <= settleTolerance_() && fastest <= settleVelocity_()) return finishMotion(t);
  // guard: settle-timeout
  // loosened: t - duration > settleTimeout_() => t - duration > 2 * settleTimeout_()
  if (t - duration > settleTimeout_()) {
    std::ostringstream os;
    os << "the arm did not settle within " << settleTimeout_() << " s after the trajectory (off by "
       << worst << " rad)";
    fault(os.str());
  }
}

void JointControlActivity::finishMotion(double t) {
  executing_ = false;
  haveLastSetpoint_ = false;
  const auto& p = tcp_.position();
  const std::string late = lateThisMotion_ ? " (" + std::to_string(lateThisMotion_) +
                                                 " late cycles: the time base was held)"
                                           : std::string();
  if (braking_) {  // at rest on the path, where the brake ended
    braking_ = false;
    motionsStopped_.fetch_add(1);
    logger()->info(
        "command {}: stopped on its path (stop from {}), tcp ({:.4f}, {:.4f}, {:.4f}) m{}",
        running_.command_id, brakeSource_, p[0], p[1], p[2], late);
    publishStatus(State::Idle, "stopped");
    return;
  }
  motionsDone_.fetch_add(1);
  statusMsg_.duration_s = t;
  publishStatus(State::Done);
  logger()->info("command {}: done in {:.2f} s, tcp ({:.4f}, {:.4f}, {:.4f}) m{}",
                 running_.command_id, t, p[0], p[1], p[2], late);
  publishStatus(State::Idle);
}

// --- jogging: the arm moves while jog commands keep coming (docs/jogging.md) --------------

void JointControlActivity::readJogs() {
  const double now = toSeconds(cycle_.time);
  while (jogIn_.read(jogMsg_) == ReadResult::NewData) {
    // A stop wins over a jog as over a trajectory: one issued before it, or read in its cycle,
    // is dropped.
    const double issued = jogMsg_.issued_at > 0 ? jogMsg_.issued_at : now;
    // guard: jog-stop-wins
    // loosened: issued <= stopFence_ => issued <= stopFence_ - toSeconds(period())
    if (stoppedThisCycle_ || issued <= stopFence_) continue;
    // One motion at a time: a trajectory that runs (or a fault held) goes on, the jog is refused.
    // guard: jog-refused-while-moving
    if (executing_ || faulted_) {
      refuseJog(faulted_ ? "the driver holds after a fault: send recover first"
                         : "a trajectory runs: stop it, or wait until it is done");
      // Held on, it must be let go (a pause of the deadman time) before it moves anything, as
      // after a Stop: the arm never starts to jog by itself when the trajectory ends.
      // guard: jog-held-through-refusal
      jogStopped_ = haveJog_ = true;
      jogReceived_ = now;
      continue;
    }
    latestJog_ = jogMsg_;  // the sizes were reserved: no allocation
    jogReceived_ = now;
    haveJog_ = true;
  }
}

void JointControlActivity::refuseJog(std::string_view why) {
  // Jogs come 10 to 100 times a second: the refusal is said twice a second at most.
  const double now = toSeconds(cycle_.time);
  if (now - lastJogRefusal_ < 0.5) return;
  lastJogRefusal_ = now;
  jogReason_.assign("jog refused: ");
  jogReason_.append(why.data(), why.size());
  logger()->warn("{}", jogReason_);
  publishStatus(faulted_ ? State::Error : executing_ ? State::Moving : State::Idle, jogReason_);
}

bool JointControlActivity::startJog(double age) {
  // A command of all zeros (a released button's last) starts nothing.
  const bool moves = std::any_of(latestJog_.velocities.begin(), latestJog_.velocities.end(),
                                 [](double v) { return v != 0; }) ||
                     std::any_of(latestJog_.twist.begin(), latestJog_.twist.end(),
                                 [](double v) { return v != 0; });
  if (!haveJog_ || !(age <= jogProps_.deadman())) return false;
  if (jogStopped_) {
    if (moves) refuseJog("it was held through a Stop or a refusal: let it go, then jog again");
    return false;
  }
  if (!moves) return false;
  // Configured again at every start: the functionalities may have been swapped at run time (a
  // reload), and the controller holds them. Same sizes as before: nothing is allocated.
  const ArmKinematicsInterface& k = kinematics_.get();
  Status s = jog_.configure(jogProps_.settings(toSeconds(cycle_.period), k.limitMargin()),
                            k.limits(), kinematics_.get(), &collision_.get());
  if (s) s = jog_.start(measured_.positions);
  if (!s) {
    haveJog_ = false;
    refuseJog(s.message());
    return false;
  }
  jogging_ = true;
  jogTime_ = 0;
  haveLastSetpoint_ = false;  // from the measured joints, at rest
  std::fill(lastSetpointAcceleration_.begin(), lastSetpointAcceleration_.end(), 0.0);
  collisionGuard_.clearAllowance();  // no pair a past trajectory was leaving is skipped
  lastJog_ = jogging::JogStep{};
  lastJog_.state = jogging::JogState::Stopping;  // so that the first step is reported
  logger()->info("jog from {}",
                 latestJog_.source.empty() ? "(unnamed)" : latestJog_.source.c_str());
  return true;
}

void JointControlActivity::jog() {
  if (!measuredOk_ || faulted_) return;
  const double age = haveJog_ ? toSeconds(cycle_.time) - jogReceived_ : 1e9;
  // After a Stop the commands must pause (the button released) before a jog may start again.
  if (jogStopped_ && !jogging_ && age > jogProps_.deadman()) jogStopped_ = false;
  if (!jogging_ && !startJog(age)) return;
  const jogging::JogStep s = jogStopped_ ? jog_.stop() : jog_.step(&latestJog_, age);
  const jogging::JogSetpoint& p = jog_.setpoint();
  setpoint_ = p.q;  // same sizes: copies, no allocation
  setpointVelocity_ = p.qd;
  setpointAcceleration_ = p.qdd;
  const double dt = toSeconds(cycle_.period);
  // Every guard of a trajectory's setpoints: limits, velocity, step, acceleration, jerk,
  // tracking, collision. A refusal is a fault, as for a trajectory.
  if (!setpointIsSafe(jogTime_, dt) || !sendSetpoint()) return;
  jogTime_ += dt;
  // The jog ends once at rest with no command coming (or after a Stop); held at an obstacle or
  // a limit it stays, at rest, for the way out.
  const bool ended =
      s.state == jogging::JogState::Stopped &&
      (jogStopped_ || !(age <= jogProps_.deadman()) || s.cause == jogging::JogCause::None);
  reportJog(s, ended);
  if (ended) {
    jogging_ = false;
    haveLastSetpoint_ = false;
  }
}

void JointControlActivity::reportJog(const jogging::JogStep& s, bool ended) {
  const double now = toSeconds(cycle_.time);
  const bool changed = s.state != lastJog_.state || s.cause != lastJog_.cause ||
                       s.joint != lastJog_.joint || s.first != lastJog_.first ||
                       s.second != lastJog_.second;
  lastJog_ = s;
  if (!changed && !ended && now - lastJogReport_ < progressInterval_()) return;
  lastJogReport_ = now;
  jog_.describe(s, jogReason_);
  if (jogStopped_ && ended) jogReason_.assign("stopped");
  if (ended) logger()->info("{}", jogReason_);
  // While jogging_ the status names no command (the last trajectory's id is not the jog's).
  publishStatus(ended ? State::Idle : State::Moving, jogReason_);
}

// --- faults and status ----------------------------------------------------------------------

void JointControlActivity::fault(const std::string& reason) {
  // Braking starts here, before the error is reported and the other activities are stopped.
  // guard: stop-on-fault
  if (arm_) arm_->stop();
  if (executing_) motionsFailed_.fetch_add(1);
  executing_ = braking_ = jogging_ = false;
  faulted_ = true;
  faultReason_ = reason;
  // With EndOnFault the activity's failure logs it; a driver that holds says so itself.
  if (!endOnFault_())
    logger()->error("fault, holding until recover: {} (the arm says it is {})", reason,
                    arm_ ? toString(arm_->status()) : "absent");
  publishStatus(State::Error, reason);
}

void JointControlActivity::publishStatus(State state, std::string_view reason) {
  statusMsg_.state = state;
  statusMsg_.command_id = jogging_ ? 0 : running_.command_id;
  statusMsg_.tcp = tcp_;
  statusMsg_.joints = measured_.positions;
  statusMsg_.max_path_deviation_m = maxDeviation_;
  statusMsg_.planned_max_path_deviation_m = plannedDeviation_;
  statusMsg_.distance_to_goal_m =
      executing_ || state == State::Done ? positionDistance(tcp_, lineEnd_) : 0.0;
  statusMsg_.reason.assign(reason.data(), reason.size());
  status_.write(statusMsg_);
}

}  // namespace star::arm_driver
