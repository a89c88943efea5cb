// A `// guard: <name>` line marks each check that keeps a jog safe for scripts/mutation-test.sh
// (docs/testing.md); test/safety/test_jog_guards.cpp must fail without each.
#include "star/jogging/JogController.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace star::jogging {

namespace {

// Eigen's fixed-capacity types: nothing reaches the heap in step().
constexpr size_t kMaxJoints = 8;
using JacobianMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxJoints>;
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
using Twist = Eigen::Matrix<double, 6, 1>;
using Svd = Eigen::JacobiSVD<JacobianMatrix, Eigen::ColPivHouseholderQRPreconditioner>;

constexpr double kInf = std::numeric_limits<double>::infinity();
// How far ahead the direction of a jog is probed: whether it approaches a singularity or an
// obstacle (s of motion at the target velocity).
constexpr double kProbeAhead_s = 0.05;
// A velocity below this (rad/s) and an acceleration below this (rad/s^2) is at rest.
constexpr double kRestVelocity = 1e-6, kRestAcceleration = 1e-5;
// Changes of clearance (m) and of the condition number (relative) smaller than these are
// rounding, not a direction: a pair whose distance the jog does not change stays "not closer".
constexpr double kStoppedScale = 0.01;
constexpr double kClearanceRounding = 1e-9, kConditionRounding = 1e-9;

JacobianMatrix toMatrix(const ToolJacobian& j) {
  JacobianMatrix m(6, static_cast<Eigen::Index>(j.joints()));
  for (size_t c = 0; c < j.joints(); ++c)
    for (size_t r = 0; r < 6; ++r)
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = j(r, c);
  return m;
}

double conditionOf(const Svd& svd) {
  const auto& s = svd.singularValues();
  const double smallest = s(s.size() - 1);
  return smallest > 1e-12 * s(0) ? s(0) / smallest : kInf;
}

bool positiveFinite(double v) { return std::isfinite(v) && v > 0; }

// The stopping distance (rad) from speed v with the acceleration a and jerk j, from a state of
// no acceleration; an upper bound also when v < a^2 / j (then the acceleration limit is never
// reached). Solved for v: the speed that still stops within d.
double speedThatStopsWithin(double d, double a, double j) {
  if (d <= 0) return 0;
  const double b = a * a / j;
  return 0.5 * (-b + std::sqrt(b * b + 8 * a * d));
}

}  // namespace

const char* toString(JogState s) {
  switch (s) {
    case JogState::Moving:
      return "moving";
    case JogState::Slowed:
      return "slowed";
    case JogState::Stopping:
      return "stopping";
    case JogState::Stopped:
      return "stopped";
  }
  return "?";
}

const char* toString(JogCause c) {
  switch (c) {
    case JogCause::None:
      return "none";
    case JogCause::Deadman:
      return "deadman";
    case JogCause::Refused:
      return "refused";
    case JogCause::Singular:
      return "singular";
    case JogCause::JointLimit:
      return "joint limit";
    case JogCause::Obstacle:
      return "obstacle";
    case JogCause::Kinematics:
      return "kinematics";
  }
  return "?";
}

namespace {

std::string valueOf(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

// "JogA (1) must be below JogB (0.5)": the properties a user sets, with their values.
Status needBelow(const char* lowName, double low, const char* highName, double high, bool orEqual) {
  if (orEqual ? low <= high : low < high) return Status::Ok();
  return Status::Failure(std::string("jog settings: ") + lowName + " (" + valueOf(low) +
                         ") must be " + (orEqual ? "at most " : "below ") + highName + " (" +
                         valueOf(high) + ")");
}

Status checkLimits(const JointLimits& l, size_t n) {
  if (n == 0 || n > kMaxJoints)
    return Status::Failure("jogging: " + std::to_string(n) + " joints (1 to " +
                           std::to_string(kMaxJoints) + " supported)");
  for (const auto* v : {&l.lower, &l.upper, &l.maxVelocity, &l.maxAcceleration, &l.maxJerk})
    if (v->size() != n)
      return Status::Failure(
          "jogging: the joint limits need lower, upper, velocity, "
          "acceleration and jerk for each of the " +
          std::to_string(n) + " joints (a jog is jerk-limited)");
  for (size_t j = 0; j < n; ++j)
    if (!(positiveFinite(l.maxVelocity[j]) && positiveFinite(l.maxAcceleration[j]) &&
          positiveFinite(l.maxJerk[j]) && l.lower[j] < l.upper[j]))
      return Status::Failure("jogging: joint " + std::to_string(j + 1) +
                             "'s limits are not positive, finite and ordered");
  return Status::Ok();
}

}  // namespace

Status checkJogSettings(const JogSettings& s) {
  for (double v : {s.period_s, s.deadman_s, s.maxToolSpeed, s.maxToolAngularSpeed, s.limitMargin,
                   s.singularSlowdown, s.singularStop, s.damping, s.jointSlowdown, s.jointStop,
                   s.slowdownClearance, s.stopClearance, s.selfSlowdownClearance})
    if (!positiveFinite(v))
      return Status::Failure("jog settings: every value must be > 0 and finite");
  if (s.limitMargin > 1)
    return Status::Failure("jog settings: the limit margin (" + valueOf(s.limitMargin) +
                           ") is above 1");
  if (s.singularSlowdown < 1)
    return Status::Failure("jog settings: JogSingularSlowdown (" + valueOf(s.singularSlowdown) +
                           ") must be at least 1");
  Status verdict = needBelow("JogSingularSlowdown", s.singularSlowdown, "JogSingularStop",
                             s.singularStop, false);
  if (verdict)
    verdict = needBelow("JogJointStop", s.jointStop, "JogJointSlowdown", s.jointSlowdown, false);
  if (verdict)
    verdict = needBelow("JogStopClearance", s.stopClearance, "JogSelfSlowdownClearance",
                        s.selfSlowdownClearance, false);
  if (verdict)
    verdict = needBelow("JogSelfSlowdownClearance", s.selfSlowdownClearance, "JogSlowdownClearance",
                        s.slowdownClearance, true);
  return verdict;
}

Status JogController::configure(const JogSettings& settings, const JointLimits& limits,
                                ArmKinematicsInterface& kinematics, CollisionInterface* collision) {
  configured_ = started_ = false;
  const size_t n = kinematics.jointCount();
  if (Status bad = checkJogSettings(settings); !bad) return bad;
  if (Status bad = checkLimits(limits, n); !bad) return bad;
  if (collision)
    if (Status bad = chainMismatch(kinematics, *collision); !bad) return bad;
  settings_ = settings;
  limits_ = limits;
  kinematics_ = &kinematics;
  collision_ = collision;
  joints_ = n;
  axes_.resize(n);
  for (size_t j = 0; j < n; ++j)
    axes_[j] = {limits.maxVelocity[j] * settings.limitMargin,
                limits.maxAcceleration[j] * settings.limitMargin,
                limits.maxJerk[j] * settings.limitMargin};
  for (JogSetpoint* s : {&current_, &next_}) {
    s->q.assign(n, 0.0);
    s->qd.assign(n, 0.0);
    s->qdd.assign(n, 0.0);
  }
  target_.assign(n, 0.0);
  probe_.assign(n, 0.0);
  rest_.assign(n, 0.0);
  jacobian_.reset(n);
  robotBody_.clear();
  if (collision)
    for (const std::string& b : collision->bodies())
      robotBody_.push_back(b.rfind("scene:", 0) != 0);
  findConstantPair();
  configured_ = true;
  return Status::Ok();
}

// A pair of the arm's own bodies that is the closest at the same distance whatever the joints
// (on the P-Rob 3, link 5 and the flange: two cylinders on joint 6's axis, 14 mm apart) would
// hide every other pair from the clearance query, which gives the closest only: the obstacles
// would slow a jog only once they are nearer than it. Such a pair no jog can bring closer; it is
// left out of the jog's clearance (never out of the driver's collision guard). Found on a fixed
// spread of configurations: the closest pair in at least half of them, always at one distance.
void JogController::findConstantPair() {
  skipFirst_ = skipSecond_ = CollisionResult::kNone;
  if (!collision_) return;
  constexpr int kSamples = 16;
  int first = CollisionResult::kNone, second = CollisionResult::kNone, seen = 0;
  double distance = 0;
  for (int k = 0; k < kSamples; ++k) {
    for (size_t j = 0; j < joints_; ++j) {
      // A Kronecker sequence: each joint's fraction of its range steps by an irrational amount.
      const double f = std::fmod(0.5 + (k + 1) * std::sqrt(2.0 + static_cast<double>(j)), 1.0);
      probe_[j] = limits_.lower[j] + f * (limits_.upper[j] - limits_.lower[j]);
    }
    const CollisionResult r = collision_->checkConfiguration(probe_, CollisionQuery::Clearance);
    if (!r.clear() || r.first < 0) continue;
    if (seen == 0) first = r.first, second = r.second, distance = r.clearance;
    if (!r.samePair(first, second)) continue;
    if (std::fabs(r.clearance - distance) > 1e-6) return;
    ++seen;
  }
  if (2 * seen >= kSamples) skipFirst_ = first, skipSecond_ = second;
}

Status JogController::start(const std::vector<double>& q) {
  if (!configured_) return Status::Failure("jogging: start before configure");
  if (Status bad = checkJointLimits(limits_, q, "jog start", 1e-6); !bad) return bad;
  std::copy(q.begin(), q.end(), current_.q.begin());
  std::fill(current_.qd.begin(), current_.qd.end(), 0.0);
  std::fill(current_.qdd.begin(), current_.qdd.end(), 0.0);
  CollisionResult r;
  clearanceNow_ = restClearance_ = clearanceAt(current_.q, r);
  restCondition_ = 1;
  started_ = true;
  return Status::Ok();
}

bool JogController::atRest() const {
  for (size_t j = 0; j < joints_; ++j)
    if (std::fabs(current_.qd[j]) > kRestVelocity || std::fabs(current_.qdd[j]) > kRestAcceleration)
      return false;
  return true;
}

JogStep JogController::step(const manipulation_msgs::JogCommand* command, double age_s) {
  JogStep out;
  if (!started_) return out;
  bool stale = !command;
  // guard: jog-deadman
  // loosened: age_s <= settings_.deadman_s => age_s <= 2 * settings_.deadman_s
  if (!(age_s <= settings_.deadman_s)) stale = true;
  bool moving = false;
  if (stale)
    out.cause = JogCause::Deadman;
  else
    moving = targetFor(*command, out);
  if (!moving) {
    brake();
    return finish(out, true);
  }
  // The slowest of the three reasons to slow is the one named.
  double scale = 1;
  JogStep why = out;
  auto slowest = [&](JogStep candidate, double (JogController::*rule)(JogStep&)) {
    const double s = (this->*rule)(candidate);
    if (s < scale) scale = s, why = candidate;
  };
  if (twistJog_) slowest(out, &JogController::singularScale);
  slowest(out, &JogController::jointLimitScale);
  slowest(out, &JogController::obstacleScale);
  why.condition = out.condition;
  // Below 1 % of the commanded speed a taper has stopped the jog: it stands still instead of
  // creeping towards the stop threshold ever more slowly.
  if (scale < kStoppedScale) scale = 0;
  why.scale = scale;
  follow(scale);
  if (!restIsSafe(why)) {
    brake();
    return finish(why, true);
  }
  accept();
  return finish(why, false);
}

JogStep JogController::stop() {
  JogStep out;
  if (!started_) return out;
  brake();
  return finish(out, true);
}

JogStep JogController::finish(JogStep out, bool braking) {
  out.clearance = clearanceNow_;
  if (braking || out.scale <= 0) {
    out.scale = 0;
    out.state = atRest() ? JogState::Stopped : JogState::Stopping;
  } else {
    out.state = out.scale < 1 - 1e-9 ? JogState::Slowed : JogState::Moving;
    if (out.state == JogState::Moving) out.cause = JogCause::None;
  }
  return out;
}

// target_ from the command: false when there is nothing to move (all zero, refused, failed).
bool JogController::targetFor(const manipulation_msgs::JogCommand& command, JogStep& out) {
  out.command = manipulation_msgs::checkJogCommand(command, joints_);
  // guard: jog-command-check
  if (!out.command.ok()) {
    out.cause = JogCause::Refused;
    return false;
  }
  twistJog_ = command.frame != manipulation_msgs::JogCommand::Frame::Joint;
  if (twistJog_) return twistTarget(command, out);
  // A joint jog keeps its direction: every joint is slowed by the factor of the one most over
  // its velocity limit.
  double over = 1;
  for (size_t j = 0; j < joints_; ++j) {
    target_[j] = command.velocities[j] * command.speed;
    over = std::max(over, std::fabs(target_[j]) / axes_[j].velocity);
  }
  bool any = false;
  for (size_t j = 0; j < joints_; ++j) {
    target_[j] /= over;
    any = any || target_[j] != 0;
  }
  return any;
}

bool JogController::twistTarget(const manipulation_msgs::JogCommand& command, JogStep& out) {
  Twist t;
  for (int i = 0; i < 6; ++i) t(i) = command.twist[static_cast<size_t>(i)] * command.speed;
  if (t.isZero(0)) return false;
  Transform3D tool;
  const bool ok = kinematics_->computeDirectKinematics(current_.q, tool).ok() &&
                  kinematics_->computeJacobian(current_.q, jacobian_).ok();
  if (!ok) {
    out.cause = JogCause::Kinematics;
    return false;
  }
  if (command.frame == manipulation_msgs::JogCommand::Frame::Tool) {
    Eigen::Matrix3d r;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) r(i, k) = tool.r(i, k);
    t.head<3>() = r * t.head<3>().eval();
    t.tail<3>() = r * t.tail<3>().eval();
  }
  // The tool's speed limits, direction kept.
  const double lin = t.head<3>().norm(), ang = t.tail<3>().norm();
  t *= std::min({1.0, lin > 0 ? settings_.maxToolSpeed / lin : 1.0,
                 ang > 0 ? settings_.maxToolAngularSpeed / ang : 1.0});
  const JacobianMatrix jm = toMatrix(jacobian_);
  const Svd svd(jm, Eigen::ComputeThinU | Eigen::ComputeThinV);
  out.condition = conditionOf(svd);
  // Damped least squares: the damping grows from 0 where the condition number passes the
  // slowdown threshold to `damping` where the smallest singular value is 0 (Maciejewski &
  // Klein's schedule), so that far from a singularity the twist is met exactly.
  const auto& s = svd.singularValues();
  const double edge = s(0) / settings_.singularSlowdown, smallest = s(s.size() - 1);
  const double lambda2 = smallest < edge ? (1 - (smallest / edge) * (smallest / edge)) *
                                               settings_.damping * settings_.damping
                                         : 0.0;
  JointVector sigma(s.size());
  for (Eigen::Index i = 0; i < s.size(); ++i) sigma(i) = s(i) / (s(i) * s(i) + lambda2 + 1e-300);
  const JointVector qd = svd.matrixV() * (sigma.asDiagonal() * (svd.matrixU().transpose() * t));
  double over = 1;
  for (size_t j = 0; j < joints_; ++j)
    over = std::max(over, std::fabs(qd(static_cast<Eigen::Index>(j))) / axes_[j].velocity);
  for (size_t j = 0; j < joints_; ++j) target_[j] = qd(static_cast<Eigen::Index>(j)) / over;
  return true;
}

// Where the target velocity takes the arm in kProbeAhead_s: the direction of the jog.
void JogController::probeAhead() {
  for (size_t j = 0; j < joints_; ++j) probe_[j] = current_.q[j] + target_[j] * kProbeAhead_s;
}

double JogController::conditionAt(const std::vector<double>& q, bool& ok) {
  ok = kinematics_->computeJacobian(q, jacobian_).ok();
  if (!ok) return kInf;
  return conditionOf(Svd(toMatrix(jacobian_)));
}

// moveit_servo's rule: slowing from the slowdown threshold, linearly, to 0 at the stop
// threshold, and only when the jog makes the condition number rise (the way out is free). The
// condition number is the larger of now and where braking would end: the taper then holds the
// rest point short of the stop threshold instead of the setpoint, so that the jog slows in time.
double JogController::singularScale(JogStep& out) {
  const double condition = std::max(out.condition, restCondition_);
  if (!(condition > settings_.singularSlowdown)) return 1;
  probeAhead();
  bool ok = false;
  const double ahead = conditionAt(probe_, ok);
  if (ok && !(ahead > out.condition * (1 + kConditionRounding))) return 1;
  out.cause = JogCause::Singular;
  if (!std::isfinite(condition)) return 0;
  return std::clamp(
      (settings_.singularStop - condition) / (settings_.singularStop - settings_.singularSlowdown),
      0.0, 1.0);
}

// Each joint moving towards a limit: a linear taper over the slowdown margin, and never faster
// than what stops (at half the acceleration, for the follower's lag) before jointStop.
double JogController::jointLimitScale(JogStep& out) {
  double scale = 1;
  for (size_t j = 0; j < joints_; ++j) {
    const double v = target_[j];
    if (v == 0) continue;
    const double room =
        (v > 0 ? limits_.upper[j] - current_.q[j] : current_.q[j] - limits_.lower[j]) -
        settings_.jointStop;
    const double taper = room / (settings_.jointSlowdown - settings_.jointStop);
    const double stops =
        speedThatStopsWithin(room, 0.5 * axes_[j].acceleration, axes_[j].jerk) / std::fabs(v);
    const double s = std::clamp(std::min(taper, stops), 0.0, 1.0);
    if (s < scale) {
      scale = s;
      out.cause = JogCause::JointLimit;
      out.joint = j;
    }
  }
  return scale;
}

// Slowing as the clearance falls from slowdownClearance to stopClearance, as sqrt (a constant
// deceleration's speed over the distance left), only when the jog makes it fall. As for
// singularities, the clearance is the smaller of now and where braking would end.
double JogController::obstacleScale(JogStep& out) {
  const double clearance = std::min(clearanceNow_, restClearance_);
  if (!collision_ || !(clearance < settings_.slowdownClearance)) return 1;
  probeAhead();
  CollisionResult r;
  const double ahead = clearanceAt(probe_, r);
  if (ahead >= clearanceNow_ - kClearanceRounding) return 1;
  const double band = selfPair(r) ? settings_.selfSlowdownClearance : settings_.slowdownClearance;
  if (!(clearance < band)) return 1;
  out.cause = JogCause::Obstacle;
  out.first = r.first;
  out.second = r.second;
  const double room = (clearance - settings_.stopClearance) / (band - settings_.stopClearance);
  return room <= 0 ? 0 : std::sqrt(std::min(room, 1.0));
}

// Two links of the arm: both padded, both where the controller puts them (no scene model's
// error), so that they may come nearer before the jog slows.
bool JogController::selfPair(const CollisionResult& r) const {
  const auto robot = [&](int i) {
    return i >= 0 && static_cast<size_t>(i) < robotBody_.size() &&
           robotBody_[static_cast<size_t>(i)];
  };
  return robot(r.first) && robot(r.second);
}

double JogController::clearanceAt(const std::vector<double>& q, CollisionResult& result) {
  if (!collision_) return kInf;
  result = collision_->checkConfiguration(q, CollisionQuery::Clearance, skipFirst_, skipSecond_);
  if (result.code == CollisionStatus::InvalidInput) return -kInf;
  return result.clearance;
}

}  // namespace star::jogging

namespace star::jogging {

// Each joint's velocity towards the target along the fastest jerk-limited approach that does
// not overshoot: the acceleration a velocity error e allows is sqrt(2 J |e|) (what brakes the
// acceleration back to 0 just as e reaches 0), at most A; the jerk moves towards it, at most J.
// Integrated exactly for the period's constant jerk.
void JogController::follow(double scale) {
  const double dt = settings_.period_s;
  for (size_t j = 0; j < joints_; ++j) {
    const trajectory::AxisLimits& lim = axes_[j];
    const double v = current_.qd[j], a = current_.qdd[j];
    const double goal = target_[j] * scale, e = goal - v;
    // Within one period's reach of the goal with the acceleration ramped to 0: land on it (the
    // rule below would chatter around it by a jerk step each period).
    if (std::fabs(a) <= lim.jerk * dt &&
        std::fabs(goal - (v + 0.5 * a * dt)) <= 0.5 * lim.jerk * dt * dt) {
      next_.qdd[j] = 0;
      next_.qd[j] = goal;
      next_.q[j] = current_.q[j] + 0.5 * (v + goal) * dt;
      continue;
    }
    const double wanted =
        std::copysign(std::min(lim.acceleration, std::sqrt(2 * lim.jerk * std::fabs(e))), e);
    const double jerk = std::clamp((wanted - a) / dt, -lim.jerk, lim.jerk);
    const double a1 = std::clamp(a + jerk * dt, -lim.acceleration, lim.acceleration);
    next_.qdd[j] = a1;
    next_.qd[j] = v + 0.5 * (a + a1) * dt;
    next_.q[j] = current_.q[j] + v * dt + (2 * a + a1) / 6 * dt * dt;
  }
}

// The invariant that makes every jog stop in time: a setpoint is taken only if braking from it
// (each joint's time-optimal jerk-limited stop) comes to rest inside the limits and clear of
// obstacles, or at least no deeper than where the arm is now (the way out is free). Braking
// from a taken setpoint therefore always ends where a check said it may.
bool JogController::restIsSafe(JogStep& out) {
  for (size_t j = 0; j < joints_; ++j) {
    const trajectory::AxisLimits& lim = axes_[j];
    const double a = std::clamp(next_.qdd[j], -lim.acceleration, lim.acceleration);
    if (!trajectory::JerkLimitedProfile::stopFrom(next_.qd[j], a, lim, stopProfile_).ok()) {
      out.cause = JogCause::Kinematics;
      return false;
    }
    rest_[j] = next_.q[j] + stopProfile_.finalPosition();
  }
  if (!restWithinLimits(out) || !restClear(out)) return false;
  double condition = 1;
  if (twistJog_) {
    bool ok = false;
    condition = conditionAt(rest_, ok);
    // guard: jog-singular-stop
    // loosened: condition > settings_.singularStop => condition > 2 * settings_.singularStop
    if (!ok || (condition > settings_.singularStop &&
                condition > out.condition * (1 + kConditionRounding))) {
      out.cause = ok ? JogCause::Singular : JogCause::Kinematics;
      return false;
    }
  }
  restCondition_ = condition;
  return true;
}

bool JogController::restWithinLimits(JogStep& out) const {
  for (size_t j = 0; j < joints_; ++j) {
    const double low = limits_.lower[j] + settings_.jointStop;
    const double high = limits_.upper[j] - settings_.jointStop;
    const double q = current_.q[j], rest = rest_[j];
    // guard: jog-joint-limit
    // loosened: rest > high && rest > q => rest > high + settings_.jointStop && rest > q
    if ((rest > high && rest > q) || (rest < low && rest < q)) {
      out.cause = JogCause::JointLimit;
      out.joint = j;
      return false;
    }
  }
  return true;
}

bool JogController::restClear(JogStep& out) {
  if (!collision_) {
    nextClearance_ = kInf;
    return true;
  }
  CollisionResult atNext, atRest;
  nextClearance_ = clearanceAt(next_.q, atNext);
  const double rest = clearanceAt(rest_, atRest);
  const double closest = std::min(nextClearance_, rest);
  // guard: jog-obstacle-stop
  // loosened: closest >= settings_.stopClearance => closest >= 0.5 * settings_.stopClearance
  if (!(closest >= settings_.stopClearance) && !(closest >= clearanceNow_ - kClearanceRounding)) {
    const CollisionResult& r = rest < nextClearance_ ? atRest : atNext;
    out.cause = JogCause::Obstacle;
    out.first = r.first;
    out.second = r.second;
    return false;
  }
  restClearance_ = rest;
  return true;
}

// Each joint's time-optimal jerk-limited stop, one period of it.
void JogController::brake() {
  const double dt = settings_.period_s;
  for (size_t j = 0; j < joints_; ++j) {
    const trajectory::AxisLimits& lim = axes_[j];
    const double a = std::clamp(current_.qdd[j], -lim.acceleration, lim.acceleration);
    trajectory::AxisState s;  // at rest where it is, if the stop cannot be made (never: a is in)
    if (trajectory::JerkLimitedProfile::stopFrom(current_.qd[j], a, lim, stopProfile_).ok())
      s = stopProfile_.at(dt);
    next_.q[j] = current_.q[j] + s.position;
    next_.qd[j] = s.velocity;
    next_.qdd[j] = s.acceleration;
  }
  CollisionResult r;
  nextClearance_ = clearanceAt(next_.q, r);
  accept();
}

void JogController::accept() {
  std::swap(current_, next_);
  clearanceNow_ = nextClearance_;
}

void JogController::describe(const JogStep& step, std::string& out) const {
  char cause[192] = "";
  switch (step.cause) {
    case JogCause::None:
      break;
    case JogCause::Deadman:
      std::snprintf(cause, sizeof cause, ": deadman (no jog command for %g s)",
                    settings_.deadman_s);
      break;
    case JogCause::Refused:
      std::snprintf(cause, sizeof cause, ": the jog command was refused (%s)",
                    manipulation_msgs::describe(step.command).c_str());
      break;
    case JogCause::Singular:
      std::snprintf(cause, sizeof cause, ": near a singularity (condition number %.0f)",
                    step.condition);
      break;
    case JogCause::JointLimit:
      std::snprintf(cause, sizeof cause, ": limit of joint %zu", step.joint + 1);
      break;
    case JogCause::Obstacle:
      std::snprintf(cause, sizeof cause, ": obstacle (%s and %s, clearance %.3f m)",
                    collision_ ? collision_->bodyName(step.first).c_str() : "?",
                    collision_ ? collision_->bodyName(step.second).c_str() : "?", step.clearance);
      break;
    case JogCause::Kinematics:
      std::snprintf(cause, sizeof cause, ": the kinematics failed at the setpoint");
      break;
  }
  char text[256];
  if (step.state == JogState::Slowed)
    std::snprintf(text, sizeof text, "jog slowed to %.0f %%%s", step.scale * 100, cause);
  else
    std::snprintf(text, sizeof text, "jog %s%s", toString(step.state), cause);
  out.assign(text);
}

}  // namespace star::jogging
