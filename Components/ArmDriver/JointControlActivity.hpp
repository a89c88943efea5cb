#pragma once
// JointControlActivity (periodic): reads the arm every period and publishes joint_state;
// streams the trajectory received on joint_trajectory to the arm, checking each setpoint
// against the joint limits, the speed limits and the measured state first. On any failure it
// stops the arm, reports on arm_status and goes to Error: nothing more is sent.
#include "CollisionGuard.hpp"
#include "star/ArmInterface.hpp"
#include "star/Component.hpp"
#include "star/manipulation_msgs/ArmStatus.hpp"
#include "star/manipulation_msgs/JointState.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"

namespace star::arm_driver {

class JointControlActivity final : public PeriodicActivity {
 public:
  explicit JointControlActivity(StarComponent& owner);
  // Cycles that came late (more than a quarter period after one period since the previous one):
  // the trajectory's time base advanced by one period only, never by the time that passed.
  uint64_t lateCycles() const { return lateCycles_.load(); }
  uint64_t motionsDone() const { return motionsDone_.load(); }
  uint64_t motionsFailed() const { return motionsFailed_.load(); }

 protected:
  Status setup() override;
  Status task() override;
  Status quit() override;

 private:
  // Validates a received trajectory; empty when it may run.
  std::string check(const manipulation_msgs::JointTrajectory& t) const;
  void sample(double t);  // into setpoint_ / setpointVelocity_
  Status abort(const std::string& reason);
  void publishStatus(manipulation_msgs::ArmStatus::State state, const std::string& reason = {});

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

  VFunctionality<ArmInterface> arm_{"ArmInterface", "arm_simulated"};
  VFunctionality<ArmKinematicsInterface> kinematics_{"Kinematics", "arm_prob3_kinematics"};
  VFunctionality<CollisionInterface> collision_{"Collision", "fcl_collision"};
  mutable SetpointGuard collisionGuard_;  // check() accepts, task() checks each setpoint
  VSubscriber<manipulation_msgs::JointTrajectory> trajectoryIn_{"joint_trajectory",
                                                                Semantics::queue(4)};
  VPublisher<manipulation_msgs::JointState> jointState_{"joint_state"};
  VPublisher<manipulation_msgs::JointState> jointCommand_{"joint_command"};
  VPublisher<manipulation_msgs::ArmStatus> status_{"arm_status"};

  manipulation_msgs::JointState measured_, command_;
  manipulation_msgs::JointTrajectory incoming_, running_;
  manipulation_msgs::ArmStatus statusMsg_;
  bool executing_ = false;
  // The running trajectory's time: it advances by the time since the previous cycle, but never
  // by more than one period, so that a late cycle never makes the setpoint jump ahead.
  double trajectoryTime_ = 0;
  Time lastCycle_{0};
  bool haveLastCycle_ = false;
  std::atomic<uint64_t> lateCycles_{0}, motionsDone_{0}, motionsFailed_{0};
  uint64_t lateThisMotion_ = 0;
  double plannedDeviation_ = 0;  // of the sent setpoints from the line
  Transform3D setpointTcp_;
  double lastProgress_ = -1;
  size_t segment_ = 0;  // index of the trajectory point at or before the sampled time
  std::vector<double> setpoint_, setpointVelocity_, lastSetpoint_;
  bool haveLastSetpoint_ = false;
  Transform3D lineStart_, lineEnd_, tcp_;
  double maxDeviation_ = 0;
};

}  // namespace star::arm_driver
