// A `// guard: <name>` line marks each check that keeps a jog safe for scripts/mutation-test.sh
// (docs/testing.md); test/safety/test_jog_guards.cpp must fail without each.
#include "star/jogging/JogController.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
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
// s: the longest stop brakeRestFrom() follows (a stop is well under a second on the P-Rob 3).
constexpr double kMaxBrake_s = 10;
// Of the acceleration and jerk a twist's joint velocities allow, what its speed fraction ramps
// with: the rest lets the joints follow the Jacobian's turning (followTwist()).
constexpr double kReferenceShare = 0.9;
// 1/s: how fast a twist jog closes its drift off the line (holdLine()): an error of 1 mm is
// corrected at 1 cm/s, in about 0.1 s (ten periods: far from the loop's stability edge).
constexpr double kHoldGain = 10;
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
  for (JogSetpoint* s : {&current_, &next_, &brakeA_, &brakeB_, &goal_}) {
    s->q.assign(n, 0.0);
    s->qd.assign(n, 0.0);
    s->qdd.assign(n, 0.0);
  }
  target_.assign(n, 0.0);
  lastTarget_.assign(n, 0.0);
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
  haveTwist_ = fractionLive_ = haveAnchor_ = false;
  started_ = true;
  return Status::Ok();
}

bool JogController::atRest() const { return isAtRest(current_); }

bool JogController::isAtRest(const JogSetpoint& s) const {
  for (size_t j = 0; j < joints_; ++j)
    if (std::fabs(s.qd[j]) > kRestVelocity || std::fabs(s.qdd[j]) > kRestAcceleration) return false;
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
  // A twist jog let go (the deadman, or a zero command: a key released) runs its twist down to
  // rest, the tool on its line; whatever else ends a jog brakes every joint at once.
  const bool runDown = !moving && runDownTarget(out);
  if (!moving && !runDown) {
    brake();
    return finish(out, true);
  }
  // The slowest of the three reasons to slow is the one named.
  double scale = runDown ? 0.0 : 1.0;
  JogStep why = out;
  auto slowest = [&](JogStep candidate, double (JogController::*rule)(JogStep&)) {
    const double s = (this->*rule)(candidate);
    if (s < scale) scale = s, why = candidate;
  };
  if (!runDown) {
    if (twistJog_) slowest(out, &JogController::singularScale);
    slowest(out, &JogController::jointLimitScale);
    slowest(out, &JogController::obstacleScale);
  }
  why.condition = out.condition;
  // Below 1 % of the commanded speed a taper has stopped the jog: it stands still instead of
  // creeping towards the stop threshold ever more slowly.
  if (scale < kStoppedScale) scale = 0;
  why.scale = scale;
  if (twistJog_)
    followTwist(scale);
  else
    follow(scale);
  if (!restIsSafe(why)) {
    brake();
    return finish(why, true);
  }
  accept();
  return finish(why, runDown);
}

// The last twist again, for a run-down: false (brake instead) when there is none, the arm is at
// rest, the jog ended for a reason that is not a let-go, or the kinematics fails.
bool JogController::runDownTarget(JogStep& out) {
  if (!twistJog_ || !haveTwist_ || atRest()) return false;
  if (out.cause != JogCause::Deadman && out.cause != JogCause::None) return false;
  JogStep scratch;
  if (!twistTarget(lastTwist_, scratch)) return false;
  out.condition = scratch.condition;
  return true;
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
  if (twistJog_) {
    if (!twistTarget(command, out)) return false;
    // Kept for a run-down; the fields only, so that nothing is allocated.
    lastTwist_.frame = command.frame;
    lastTwist_.twist = command.twist;
    lastTwist_.speed = command.speed;
    haveTwist_ = true;
    return true;
  }
  haveTwist_ = haveAnchor_ = fractionLive_ = false;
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
  // The tool's speed limits, direction kept; then the correction back onto the line (a few
  // mm/s at most, on top of the cap).
  // stableNorm: a twist of 1e160 m/s (finite, so not refused) squared is inf, and the cap
  // would then scale it to nothing: "moving" without a motion.
  const double lin = t.head<3>().stableNorm(), ang = t.tail<3>().stableNorm();
  t *= std::min({1.0, lin > 0 ? settings_.maxToolSpeed / lin : 1.0,
                 ang > 0 ? settings_.maxToolAngularSpeed / ang : 1.0});
  holdLine(command, tool, t.data());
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

// A twist jog integrates joint velocities, and the Jacobian of one period is not the next
// one's: the tool drifts off its line by about a millimetre per 25 cm. A pendant holds the line:
// from where a twist started (the anchor, taken again when the twist changes or after a brake),
// a translation is pulled back onto its line and to its orientation, a rotation to its point,
// each error closed at kHoldGain (a screw, both at once, holds nothing: it has no line).
void JogController::holdLine(const manipulation_msgs::JogCommand& command, const Transform3D& tool,
                             double* twist) {
  Eigen::Map<Twist> t(twist);
  if (!haveAnchor_ || command.frame != anchorFrame_ || command.twist != anchorTwist_) {
    anchor_ = tool;
    anchorFrame_ = command.frame;
    anchorTwist_ = command.twist;
    haveAnchor_ = true;
    return;
  }
  const bool translation = t.tail<3>().isZero(0), rotation = t.head<3>().isZero(0);
  if (!translation && !rotation) return;
  Eigen::Vector3d moved;
  Eigen::Matrix3d r, r0;
  for (int i = 0; i < 3; ++i) {
    moved(i) = tool.position()[static_cast<size_t>(i)] - anchor_.position()[static_cast<size_t>(i)];
    for (int k = 0; k < 3; ++k) r(i, k) = tool.r(i, k), r0(i, k) = anchor_.r(i, k);
  }
  const Eigen::AngleAxisd turned(r * r0.transpose());
  Eigen::Vector3d turn = turned.angle() * turned.axis();
  if (translation) {
    const Eigen::Vector3d along = t.head<3>().normalized();
    t.head<3>() -= kHoldGain * (moved - moved.dot(along) * along);
  } else {
    const Eigen::Vector3d about = t.tail<3>().normalized();
    t.head<3>() -= kHoldGain * moved;
    turn -= turn.dot(about) * about;  // the turn about the axis is the jog's own
  }
  t.tail<3>() -= kHoldGain * turn;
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

namespace {

// The acceleration one period from now of an axis whose velocity is `error` short of its goal
// and that accelerates at `a`, limits A and J: the fastest approach that does not overshoot. The
// acceleration is brought to where ramping it to 0 at J closes what is left of the error after
// this period exactly (a1^2 / 2J = |error - (a + a1) dt / 2|, solved for a1), at most A, and
// moved towards it by at most J dt. Aiming at the end of the period, not at its start, is what
// keeps it from overshooting and ringing around the goal.
double nextAcceleration(double error, double a, double A, double J, double dt) {
  const double toward = (error > 0 || (error == 0 && a < 0)) ? 1.0 : -1.0;
  const double e = toward * error, along = toward * a;  // e >= 0
  const double c = 2 * J * e - J * dt * along;
  const double wanted =
      c >= 0 ? std::min(A, 0.5 * (-J * dt + std::sqrt(J * J * dt * dt + 4 * c))) : -A;
  const double a1 = std::clamp(wanted, along - J * dt, along + J * dt);
  return toward * a1;
}

}  // namespace

// Lands on `goal` (rest when nullptr) if every joint is within one period's reach of its
// velocity and acceleration (the rule in approach() arrives at these edges: rounding must not
// keep it from landing). All at once, or none: the rule would otherwise end a jerk step short
// or past it.
bool JogController::land(const JogSetpoint& from, const JogSetpoint* goal, JogSetpoint& to) const {
  const double dt = settings_.period_s;
  for (size_t j = 0; j < joints_; ++j) {
    const trajectory::AxisLimits& lim = axes_[j];
    const double v = from.qd[j], a = from.qdd[j];
    const double g = goal ? goal->qd[j] : 0.0, a1 = goal ? goal->qdd[j] : 0.0;
    if (!(std::fabs(a1 - a) <= lim.jerk * dt * (1 + 1e-9) && std::fabs(a1) <= lim.acceleration &&
          std::fabs(g - (v + 0.5 * (a + a1) * dt)) <= 0.5 * lim.jerk * dt * dt * (1 + 1e-9)))
      return false;
  }
  for (size_t j = 0; j < joints_; ++j) {
    const double v = from.qd[j], a = from.qdd[j], a1 = goal ? goal->qdd[j] : 0.0;
    to.qdd[j] = a1;
    to.qd[j] = goal ? goal->qd[j] : 0.0;
    to.q[j] = from.q[j] + v * dt + (2 * a + a1) / 6 * dt * dt;
  }
  return true;
}

// All joints together from `from` one period towards the velocities `goal->qd` and the
// accelerations `goal->qdd` (`goal` nullptr: rest; a twist's ramp has accelerations, which the
// joints then follow period by period), so that the velocity moves along the straight line
// to the goal. Ramping one by one, each joint in its own time-optimal way, let the tool swerve
// and pass the cap (docs/jogging.md). One profile of the velocity change: each joint follows
// nextAcceleration() with its share of the limits of the joint that binds (the smallest A / |e|
// and J / |e|), so that the binding joint moves as fast as it may and the others, scaled copies
// of it, arrive with it. A joint's share also covers the acceleration it has (|a| / rate): a
// change of target in mid-ramp leaves every joint the jerk to take its acceleration back.
void JogController::approach(const JogSetpoint& from, const JogSetpoint* goal,
                             JogSetpoint& to) const {
  if (land(from, goal, to)) return;
  const double dt = settings_.period_s;
  const auto goalOf = [&](size_t j) { return goal ? goal->qd[j] : 0.0; };
  const auto goalRateOf = [&](size_t j) { return goal ? goal->qdd[j] : 0.0; };
  double perAcceleration = kInf, perJerk = kInf;  // the binding joint's A / |e| and J / |e|
  for (size_t j = 0; j < joints_; ++j)
    if (const double e = std::fabs(goalOf(j) - from.qd[j]); e > 0) {
      perAcceleration = std::min(perAcceleration, axes_[j].acceleration / e);
      perJerk = std::min(perJerk, axes_[j].jerk / e);
    }
  // 1/s: how fast the binding joint's error may close, per unit of error (inf: none left).
  const double rate = std::min(perAcceleration, std::sqrt(2 * perJerk));
  const auto shareOf = [&](size_t j) {
    return std::isfinite(rate) ? std::max(std::fabs(goalOf(j) - from.qd[j]),
                                          std::fabs(from.qdd[j] - goalRateOf(j)) / rate)
                               : 0.0;
  };
  double shareAcceleration = kInf, shareJerk = kInf;
  for (size_t j = 0; j < joints_; ++j)
    if (const double m = shareOf(j); m > 0) {
      shareAcceleration = std::min(shareAcceleration, axes_[j].acceleration / m);
      shareJerk = std::min(shareJerk, axes_[j].jerk / m);
    }
  for (size_t j = 0; j < joints_; ++j) {
    const trajectory::AxisLimits& lim = axes_[j];
    const double v = from.qd[j], a = from.qdd[j], m = shareOf(j);
    // Without an error left (only accelerations to take back) each joint has its own limits.
    const double A = std::isfinite(shareAcceleration) && m > 0
                         ? std::min(lim.acceleration, m * shareAcceleration)
                         : lim.acceleration;
    const double J =
        std::isfinite(shareJerk) && m > 0 ? std::min(lim.jerk, m * shareJerk) : lim.jerk;
    // Relative to a goal that accelerates (a twist's ramp): the error closes with what the
    // joint has beyond the goal's own acceleration, and the joint's own jerk bounds the result.
    const double ga = goalRateOf(j);
    const double closing =
        nextAcceleration(goalOf(j) - v, a - ga, std::max(0.0, A - std::fabs(ga)), J, dt);
    const double a1 = std::clamp(std::clamp(ga + closing, a - lim.jerk * dt, a + lim.jerk * dt),
                                 -lim.acceleration, lim.acceleration);
    to.qdd[j] = a1;
    to.qd[j] = v + 0.5 * (a + a1) * dt;
    to.q[j] = from.q[j] + v * dt + (2 * a + a1) / 6 * dt * dt;
  }
}

void JogController::follow(double scale) {
  for (size_t j = 0; j < joints_; ++j) {
    goal_.qd[j] = target_[j] * scale;
    goal_.qdd[j] = 0;
  }
  approach(current_, &goal_, next_);
}

// A twist jog: the joints' velocities are target_ (the twist through the Jacobian here) times
// one speed fraction, and that fraction, not each joint, ramps towards `scale` jerk-limited (at
// kReferenceShare of the limits target_ allows, so that the joints can follow as the Jacobian
// turns target_ under them). Following target_ times `scale` at once, as a joint jog does, the
// joints lagged a target that turned as they moved, and the tool left its line and passed the
// speed cap at the end of each ramp. The fraction is the controller's own (a reference the
// joints follow, kept with the setpoint; brake() ends it); a twist that starts, or follows a
// brake, starts it from the joints' velocity and acceleration projected onto target_.
void JogController::followTwist(double scale) {
  const double dt = settings_.period_s;
  const auto turningOf = [&](size_t j) {
    return fractionLive_ ? (target_[j] - lastTarget_[j]) / dt : 0.0;
  };
  double norm = 0, along = 0, alongRate = 0, perAcceleration = kInf, perJerk = kInf;
  for (size_t j = 0; j < joints_; ++j) {
    const double t = target_[j];
    if (t == 0) continue;
    const double w = 1 / (axes_[j].velocity * axes_[j].velocity);
    norm += w * t * t;
    along += w * current_.qd[j] * t;
    alongRate += w * current_.qdd[j] * t;
    // What the joint has left for the ramp once it follows target_'s turning.
    const double left =
        kReferenceShare * axes_[j].acceleration - std::fabs(fraction_ * turningOf(j));
    perAcceleration = std::min(perAcceleration, std::max(left, 0.0) / std::fabs(t));
    perJerk = std::min(perJerk, kReferenceShare * axes_[j].jerk / std::fabs(t));
  }
  if (norm == 0) {
    fractionLive_ = false;
    follow(scale);
    return;
  }
  if (!fractionLive_) {
    fraction_ = along / norm;
    fractionRate_ = alongRate / norm;
  }
  double fraction = scale, rate = 0;  // there: landed (the rule would ring by a jerk step)
  if (!(std::fabs(fractionRate_) <= perJerk * dt &&
        std::fabs(scale - (fraction_ + 0.5 * fractionRate_ * dt)) <= 0.5 * perJerk * dt * dt)) {
    rate = nextAcceleration(scale - fraction_, fractionRate_, perAcceleration, perJerk, dt);
    fraction = fraction_ + 0.5 * (fractionRate_ + rate) * dt;
  }
  // The goal's acceleration has the ramp's and target_'s own turning (since the last period),
  // so that following it is a landing on it each period, not a lag behind it.
  for (size_t j = 0; j < joints_; ++j) {
    goal_.qd[j] = target_[j] * fraction;
    goal_.qdd[j] = target_[j] * rate + fraction * turningOf(j);
  }
  approach(current_, &goal_, next_);
  // The fraction moves on with this setpoint; a brake instead of it (the invariant) ends it.
  fractionLive_ = true;
  fraction_ = fraction;
  fractionRate_ = rate;
  std::copy(target_.begin(), target_.end(), lastTarget_.begin());
}

// Where braking from `from` (every joint together, as brake() does) comes to rest, into rest_:
// the same periods brake() would send, so the prediction is exact. False if it would not come
// to rest within kMaxBrake_s (it always does: a stop from any speed within the limits takes
// well under a second on the P-Rob 3).
bool JogController::brakeRestFrom(const JogSetpoint& from) {
  brakeA_ = from;
  const int periods = static_cast<int>(std::ceil(kMaxBrake_s / settings_.period_s));
  for (int k = 0; k < periods; ++k) {
    if (isAtRest(brakeA_)) {
      std::copy(brakeA_.q.begin(), brakeA_.q.end(), rest_.begin());
      return true;
    }
    approach(brakeA_, nullptr, brakeB_);
    std::swap(brakeA_, brakeB_);
  }
  return false;
}

// The invariant that makes every jog stop in time: a setpoint is taken only if braking from it
// (brake()'s every joint together, followed to rest) comes to rest inside the limits and clear of
// obstacles, or at least no deeper than where the arm is now (the way out is free). Braking
// from a taken setpoint therefore always ends where a check said it may.
bool JogController::restIsSafe(JogStep& out) {
  if (!brakeRestFrom(next_)) {
    out.cause = JogCause::Kinematics;
    return false;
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

// One period of the stop brakeRestFrom() predicts: every joint together, jerk-limited.
void JogController::brake() {
  fractionLive_ = haveAnchor_ = false;
  approach(current_, nullptr, next_);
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
