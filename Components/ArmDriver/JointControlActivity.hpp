#pragma once
// JointControlActivity (periodic): reads the arm every period and publishes joint_state;
// streams the trajectory received on joint_trajectory to the arm, checking each setpoint
// against the joint limits, the speed limits, the measured state and the collision scene first.
// Each period runs the steps read, requests (stop, recover), accept, then for a running motion
// sample, check, send and report, as ros2_control separates read, update and write. A failed
// check is a fault: the arm is stopped, arm_status says Error and why, and nothing more is sent
// until `recover` (or, with EndOnFault, the activity fails and the deployment ends). A stop
// command brakes a moving trajectory along its own path, jerk-limited (PathBrake), each brake
// setpoint checked like any other; a fault uses the arm's own stop at once. One motion at a
// time: a trajectory that comes while another moves is refused. The steady state allocates
// nothing (test/realtime).
#include <limits>
#include <string_view>

#include "CollisionGuard.hpp"
#include "star/ArmInterface.hpp"
#include "star/Component.hpp"
#include "star/jogging/JogController.hpp"
#include "star/jogging/JogProperties.hpp"
#include "star/manipulation_msgs/ArmStatus.hpp"
#include "star/manipulation_msgs/DriverCommands.hpp"
#include "star/manipulation_msgs/JogCommand.hpp"
#include "star/manipulation_msgs/JointState.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"
#include "star/trajectory/PathBrake.hpp"
#include "star/trajectory/Sampling.hpp"

namespace star::arm_driver {

class JointControlActivity final : public PeriodicActivity {
 public:
  explicit JointControlActivity(StarComponent& owner);
  // Cycles that came late (more than a quarter period after one period since the previous one):
  // the trajectory's time base advanced by one period only, never by the time that passed.
  uint64_t lateCycles() const { return lateCycles_.load(); }
  uint64_t motionsDone() const { return motionsDone_.load(); }
  uint64_t motionsFailed() const { return motionsFailed_.load(); }
  uint64_t motionsStopped() const { return motionsStopped_.load(); }

 protected:
  Status configureHook() override;  // the jog settings, before the arm is connected
  Status startHook() override;
  Status updateHook(const Cycle& cycle) override;
  Status stopHook() override;

 private:
  using State = manipulation_msgs::ArmStatus::State;
  // The steps of one period. Each returns false when it raised a fault.
  bool readArm();
  void advanceTime();
  void handleRequests();
  void acceptTrajectories();
  void stream();
  // This period's setpoint_, setpointVelocity_ and setpointAcceleration_: the running
  // trajectory's at `t`, or while braking, the brake's.
  void sampleSetpoint(double t);
  bool setpointIsSafe(double t, double dt);
  bool sendSetpoint();
  void report(double t, double duration);

  bool cancelledByStop(const manipulation_msgs::JointTrajectory& t) const;
  Status checkNothingMoves() const;
  Status check(const manipulation_msgs::JointTrajectory& t) const;
  void start(manipulation_msgs::JointTrajectory& accepted);
  // Stops the arm, reports Error on arm_status and holds: nothing is sent until `recover`.
  void fault(const std::string& reason);
  void stopMotion(const std::string& source);
  // A stop of a moving trajectory: a controlled brake along its path (true), or false when
  // none keeps within the limits and the arm's own stop must do.
  bool brakeAlongPath(const std::string& source);
  // The motion is over (at rest where it ended): counted, reported, the driver ready again.
  void finishMotion(double t);
  void recover(const std::string& source);
  void publishStatus(State state, std::string_view reason = {});
  // Jogging (docs/jogging.md): the jog commands read (refused while a trajectory runs or after
  // a fault), then, when no trajectory runs, one period of the jog: the controller's setpoint
  // through every setpoint guard, and its state on arm_status when it changes.
  void readJogs();
  void jog();
  bool startJog(double age);
  void reportJog(const jogging::JogStep& s, bool ended);
  void refuseJog(std::string_view why);
  void answerIncoming(State state, std::string_view reason);

  VProperty<double> startTolerance_{"StartTolerance", 0.02, "rad",
                                    "how far a new trajectory's first point may be from the "
                                    "measured joints",
                                    valid::inRange(1e-6, 1.0)};
  VProperty<double> trackingTolerance_{"TrackingTolerance", 0.1, "rad",
                                       "how far a setpoint may be from the measured joints",
                                       valid::inRange(1e-4, 1.0)};
  VProperty<double> settleTolerance_{"SettleTolerance", 1e-4, "rad",
                                     "the arm has settled when every joint is this close to the "
                                     "last point",
                                     valid::inRange(1e-9, 0.1)};
  VProperty<double> settleVelocity_{"SettleVelocity", 1e-3, "rad/s",
                                    "and every joint is slower than this",
                                    valid::inRange(1e-9, 1.0)};
  VProperty<double> settleTimeout_{"SettleTimeout", 2.0, "s",
                                   "time after the trajectory's end to settle before the "
                                   "motion counts as failed",
                                   valid::inRange(0.0, 60.0)};
  VProperty<double> progressInterval_{"ProgressInterval", 0.25, "s",
                                      "time between two progress reports",
                                      valid::inRange(0.001, 60.0)};

  VProperty<bool> endOnFault_{"EndOnFault", true, "",
                              "a fault ends the deployment (false: the driver holds, reports "
                              "Error on arm_status and waits for `recover`, as a view needs)"};

  VFunctionality<ArmInterface> arm_{"ArmInterface", "arm_simulated"};
  VFunctionality<ArmKinematicsInterface> kinematics_{"Kinematics", "arm_prob3_kinematics"};
  VFunctionality<CollisionInterface> collision_{"Collision", "fcl_collision"};
  mutable SetpointGuard collisionGuard_;
  jogging::JogProperties jogProps_;
  jogging::JogController jog_;  // check() accepts, stream() checks each setpoint
  VSubscriber<manipulation_msgs::JointTrajectory> trajectoryIn_{"joint_trajectory",
                                                                Semantics::queue(4)};
  // Queues: a stop or a recover is never lost to a second one in the same period.
  VSubscriber<manipulation_msgs::StopCommand> stopIn_{"stop", Semantics::queue(8)};
  VSubscriber<manipulation_msgs::RecoverCommand> recoverIn_{"recover", Semantics::queue(8)};
  VSubscriber<manipulation_msgs::JogCommand> jogIn_{"jog_command", Semantics::queue(8)};
  VPublisher<manipulation_msgs::JointState> jointState_{"joint_state"};
  VPublisher<manipulation_msgs::JointState> jointCommand_{"joint_command"};
  VPublisher<manipulation_msgs::ArmStatus> status_{"arm_status"};

  manipulation_msgs::JointState measured_, command_;
  manipulation_msgs::JointTrajectory incoming_, running_;
  manipulation_msgs::ArmStatus statusMsg_;
  manipulation_msgs::StopCommand stopMsg_;
  manipulation_msgs::RecoverCommand recoverMsg_;
  // The latest stop: commands issued up to stopFence_ (s on the clock: its issue time plus a
  // period) are cancelled; whether one came this cycle, and who sent it.
  double stopFence_ = -std::numeric_limits<double>::infinity();
  bool stoppedThisCycle_ = false;
  std::string stopSource_;
  bool executing_ = false;
  // The latest jog command taken and when it was read (s on the clock); whether the jog
  // controller makes the setpoints; a Stop's brake of a jog, held until the commands pause (a
  // button held through a Stop does not move the arm again: it is pressed again).
  manipulation_msgs::JogCommand jogMsg_, latestJog_;
  bool haveJog_ = false, jogging_ = false, jogStopped_ = false;
  double jogReceived_ = 0, jogTime_ = 0, lastJogRefusal_ = -1e9, lastJogReport_ = -1e9;
  jogging::JogStep lastJog_;
  std::string jogReason_;
  bool faulted_ = false;
  std::string faultReason_;
  bool measuredOk_ = false;  // this period's read succeeded
  // The running trajectory's time: it advances by the time since the previous cycle, but never
  // by more than one period, so that a late cycle never makes the setpoint jump ahead.
  double trajectoryTime_ = 0;
  Cycle cycle_{};          // this update's time and period, handed down by the activity
  Time previousCycle_{0};  // the time of the update before, for the lateness of this one
  bool haveLastCycle_ = false;
  std::atomic<uint64_t> lateCycles_{0}, motionsDone_{0}, motionsFailed_{0}, motionsStopped_{0};
  uint64_t lateThisMotion_ = 0;
  double plannedDeviation_ = 0;  // of the sent setpoints from the line
  Transform3D setpointTcp_;
  double lastProgress_ = -1;
  trajectory::TrajectorySampler sampler_;  // of running_, into the setpoint vectors
  // A stop's brake along running_'s path, while braking_: trajectoryTime_ is then brake time.
  trajectory::PathBrake brake_;
  bool braking_ = false;
  std::string brakeSource_;
  std::vector<double> setpoint_, setpointVelocity_, setpointAcceleration_, lastSetpoint_,
      lastSetpointAcceleration_;
  bool haveLastSetpoint_ = false;
  Transform3D lineStart_, lineEnd_, tcp_;
  double maxDeviation_ = 0;
};

}  // namespace star::arm_driver
