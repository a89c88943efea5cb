#pragma once
// Jogging: each driver period, the next setpoint (q, qd, qdd) of an arm that follows the latest
// JogCommand (joint velocities, or a tool twist through the Jacobian), jerk-limited, slowing and
// stopping by itself near singularities, joint limits and obstacles, and stopping when the
// commands stop coming (the deadman). docs/jogging.md says how and why.
//
// Configured once (every buffer sized there); step() never allocates. One object serves one
// thread, as the kinematics and collision functionalities it calls do.
#include <array>
#include <cstddef>
#include <vector>

#include "star/ArmKinematicsInterface.hpp"
#include "star/CollisionInterface.hpp"
#include "star/JointLimits.hpp"
#include "star/Status.hpp"
#include "star/manipulation_msgs/JogCommand.hpp"
#include "star/trajectory/JerkLimitedProfile.hpp"

namespace star::jogging {

struct JogSettings {
  double period_s = 0.01;  // the driver's period
  double deadman_s = 0.1;  // no command for this long: a jerk-limited stop
  // The tool's speed limits in a twist jog: 0.25 m/s is ISO 10218-1's reduced speed for manual
  // mode, what a teach pendant moves at.
  double maxToolSpeed = 0.25;        // m/s
  double maxToolAngularSpeed = 0.5;  // rad/s (about 30 degrees/s, a pendant's)
  double limitMargin = 0.8;          // fraction of the joint velocity, acceleration, jerk limits
  double singularSlowdown = 40;      // condition number of the Jacobian where slowing starts
  double singularStop = 80;          // where a jog towards the singularity has stopped
  double damping = 0.02;             // largest damping of the least squares (at sigma_min 0)
  double jointSlowdown = 0.15;       // rad from a limit where slowing starts
  double jointStop = 0.01;           // rad from a limit: a jog comes to rest before it
  double slowdownClearance = 0.05;   // m of (padded) clearance where slowing starts
  // m: the same for a pair of the arm's own links, which are padded twice (docs/jogging.md)
  double selfSlowdownClearance = 0.02;
  double stopClearance = 0.005;  // m: a jog towards an obstacle comes to rest before it
};

enum class JogState {
  Moving,    // at the commanded speed
  Slowed,    // slower than commanded (JogStep::cause says why)
  Stopping,  // braking to rest (cause: why)
  Stopped,   // at rest
};
const char* toString(JogState s);

enum class JogCause {
  None,        // Moving; Stopped without a command to move (all zero)
  Deadman,     // no valid command for the deadman time
  Refused,     // the latest command is invalid (JogStep::command says why): treated as none
  Singular,    // the Jacobian's condition number
  JointLimit,  // JogStep::joint (0-based) near or at a limit
  Obstacle,    // JogStep::first and second (CollisionInterface bodies) too close
  Kinematics,  // FK or the Jacobian failed: the jog brakes
};
const char* toString(JogCause c);

// What one step did, as a value (no allocation): describe() words it.
struct JogStep {
  JogState state = JogState::Stopped;
  JogCause cause = JogCause::None;
  size_t joint = 0;
  int first = CollisionResult::kNone, second = CollisionResult::kNone;
  double scale = 1;      // of the commanded speed, after every slowing
  double condition = 1;  // the Jacobian's condition number (twist jogs; else 1)
  double clearance = 0;  // m, at the new setpoint (+inf without collision checks)
  manipulation_msgs::JogCommandCheck command;  // Refused: what is wrong with the command
};

// One setpoint: where the arm must be one period from now, with its velocity and acceleration.
struct JogSetpoint {
  std::vector<double> q, qd, qdd;
};

// The first thing wrong with `settings` (a value not > 0 and finite, a slowing band not wider
// than its stop), naming the jog properties and their values: a component checks its settings
// with it at configure time, before anything is connected.
Status checkJogSettings(const JogSettings& settings);

class JogController {
 public:
  // `kinematics` (and `collision`, when given: the checks of obstacles) must outlive the
  // controller. Refuses limits without jerk, sizes that differ, settings out of range.
  Status configure(const JogSettings& settings, const JointLimits& limits,
                   ArmKinematicsInterface& kinematics, CollisionInterface* collision);
  // At rest at `q` (the measured joints: a jog starts from where the arm is).
  Status start(const std::vector<double>& q);
  // The next setpoint from the latest command (nullptr: none yet) received `age_s` ago.
  JogStep step(const manipulation_msgs::JogCommand* command, double age_s);
  // A stop now, whatever the commands say (a Stop command): brakes until at rest.
  JogStep stop();

  const JogSetpoint& setpoint() const { return current_; }
  bool atRest() const;
  // "slowed: near a singularity (condition number 62)", "stopped: deadman (no jog command for
  // 0.1 s)", "stopping: obstacle (prob3_link6 and scene:table, clearance 0.004 m)": into `out`,
  // which allocates only when it grows.
  void describe(const JogStep& step, std::string& out) const;

 private:
  bool targetFor(const manipulation_msgs::JogCommand& command, JogStep& out);
  bool twistTarget(const manipulation_msgs::JogCommand& command, JogStep& out);
  // `twist`: 6 values, vx vy vz wx wy wz in the base frame, corrected in place.
  void holdLine(const manipulation_msgs::JogCommand& command, const Transform3D& tool,
                double* twist);
  double singularScale(JogStep& out);
  double jointLimitScale(JogStep& out);
  double obstacleScale(JogStep& out);
  bool land(const JogSetpoint& from, const JogSetpoint* goal, JogSetpoint& to) const;
  void approach(const JogSetpoint& from, const JogSetpoint* goal, JogSetpoint& to) const;
  void follow(double scale);
  void followTwist(double scale);
  bool runDownTarget(JogStep& out);
  bool brakeRestFrom(const JogSetpoint& from);
  bool isAtRest(const JogSetpoint& s) const;
  bool restIsSafe(JogStep& out);
  bool restWithinLimits(JogStep& out) const;
  bool restClear(JogStep& out);
  void brake();
  void accept();
  void findConstantPair();
  void probeAhead();
  double conditionAt(const std::vector<double>& q, bool& ok);
  double clearanceAt(const std::vector<double>& q, CollisionResult& result);
  bool selfPair(const CollisionResult& r) const;
  JogStep finish(JogStep out, bool braking);

  JogSettings settings_;
  JointLimits limits_;                        // the arm's
  std::vector<trajectory::AxisLimits> axes_;  // with the margin applied
  ArmKinematicsInterface* kinematics_ = nullptr;
  CollisionInterface* collision_ = nullptr;
  size_t joints_ = 0;
  bool configured_ = false, started_ = false;

  bool twistJog_ = false;   // the latest target is a twist's (singularities matter)
  bool haveTwist_ = false;  // lastTwist_ holds the last twist that moved (for a run-down)
  manipulation_msgs::JogCommand lastTwist_;
  // Where the running twist started (holdLine()): the tool's pose and the command's twist.
  bool haveAnchor_ = false;
  Transform3D anchor_;
  manipulation_msgs::JogCommand::Frame anchorFrame_ = manipulation_msgs::JogCommand::Frame::Base;
  std::array<double, 6> anchorTwist_{};
  // A twist's speed fraction and its rate (followTwist()); live while a twist jog follows it.
  bool fractionLive_ = false;
  double fraction_ = 0, fractionRate_ = 0;
  double nextClearance_ = 0;  // at next_.q
  JogSetpoint current_, next_;
  JogSetpoint brakeA_, brakeB_;     // brakeRestFrom()'s periods
  JogSetpoint goal_;                // what approach() follows (q unused)
  std::vector<double> target_;      // rad/s: what the command asks, before slowing
  std::vector<double> lastTarget_;  // a twist's target_ of the last period
  std::vector<double> probe_, rest_;
  ToolJacobian jacobian_;
  double clearanceNow_ = 0;  // at current_.q
  // Where braking from current_ would come to rest: its clearance and condition number.
  double restClearance_ = 0, restCondition_ = 1;
  int skipFirst_ = CollisionResult::kNone, skipSecond_ = CollisionResult::kNone;
  std::vector<bool> robotBody_;  // by body index: a link of the arm (not "scene:...")
};

}  // namespace star::jogging
