#pragma once
// ToolControlActivity (sporadic): keeps the last joint_state; on each tool_command it computes
// where the tool is (FK), then a straight line (LINEAR) or a joint-space move to the IK of the
// target (JOINT: the straight segment when it is clear, else a path around the obstacles from the
// MotionPlanner functionality, planning::JointPath), publishes the plan on planned_trajectory and
// sends it on joint_trajectory, or says on arm_status why not and sends nothing. A plan-only
// command's plan is kept instead of sent, until an execute command names its id: then exactly that
// plan goes out, if the arm is still within StartTolerance of where the plan starts. The last few
// plans are kept. A goal the resting tool is already at (within AtTargetPositionTolerance and
// AtTargetOrientationTolerance) is answered Done at once: there is nothing to move, and the answer
// must not depend on sub-micron residues of the last motion.
#include <deque>

#include "star/ArmKinematicsInterface.hpp"
#include "star/CollisionInterface.hpp"
#include "star/Component.hpp"
#include "star/MotionPlanningInterface.hpp"
#include "star/manipulation_msgs/ArmStatus.hpp"
#include "star/manipulation_msgs/JointState.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"
#include "star/manipulation_msgs/PlannedTrajectory.hpp"
#include "star/manipulation_msgs/ToolMotionCommand.hpp"

namespace star::arm_driver {

class ToolControlActivity final : public SporadicActivity {
 public:
  explicit ToolControlActivity(StarComponent& owner);

 protected:
  Status configureHook() override;  // the collision model's chain must be the kinematics'

 private:
  void onToolCommand();
  // Each: ok, or why nothing was sent (or kept).
  // The newest joint state, fresh and of the arm's size, into lastJointState_.
  Status readJoints();
  // `atTarget`: the tool is already there (at rest, within the AtTarget tolerances); `out` is
  // then left empty and here_ is where the tool is.
  Status plan(const manipulation_msgs::ToolMotionCommand& cmd,
              manipulation_msgs::JointTrajectory& out, bool& atTarget);
  // What a command itself must hold before anything is planned: a finite target, a known
  // motion, a speed scale within range.
  static Status checkCommand(const manipulation_msgs::ToolMotionCommand& cmd);
  // The LINEAR motion from here_ (the tool at q) to the target, checked for collisions.
  Status planLine(const manipulation_msgs::ToolMotionCommand& cmd, const std::vector<double>& q,
                  manipulation_msgs::JointTrajectory& out);
  // The JOINT motion from q to the target, around the scene's obstacles when the straight
  // segment collides.
  Status planJoint(const manipulation_msgs::ToolMotionCommand& cmd, const std::vector<double>& q,
                   manipulation_msgs::JointTrajectory& out);
  bool atTarget(const Transform3D& target) const;
  // Done for `cmd` at once, with the tool's pose: the motion to make is none.
  Status answerAtTarget(const manipulation_msgs::ToolMotionCommand& cmd);
  // Plans and publishes on planned_trajectory; a plan-only command's plan is kept.
  Status planAndPublish(const manipulation_msgs::ToolMotionCommand& cmd);
  Status executeKeptPlan(uint64_t id, double issuedAt);
  void refuse(const manipulation_msgs::ToolMotionCommand& cmd, const std::string& why);

  VProperty<double> staleAfter_{"JointStateTimeout", 0.5, "s",
                                "a joint state older than this is stale: no motion is planned",
                                valid::inRange(0.001, 60.0)};
  VProperty<double> jointMotionStep_{"JointMotionStep", 0.01, "s",
                                     "time between the points of a JOINT motion",
                                     valid::inRange(0.001, 1.0)};

  VProperty<double> startTolerance_{"StartTolerance", 0.02, "rad",
                                    "how far any joint may have moved since a kept plan was made "
                                    "for an execute command to run it",
                                    valid::inRange(1e-6, 1.0)};
  VProperty<double> atTargetPosition_{
      "AtTargetPositionTolerance", 1e-4, "m",
      "a goal the resting tool is this close to (and within AtTargetOrientationTolerance) is "
      "answered done at once, nothing moved",
      valid::inRange(1e-9, 0.01)};
  VProperty<double> atTargetOrientation_{"AtTargetOrientationTolerance", 1e-3, "rad",
                                         "...and this close to in orientation",
                                         valid::inRange(1e-9, 0.1)};
  VFunctionality<ArmKinematicsInterface> kinematics_{"Kinematics", "arm_prob3_kinematics"};
  VFunctionality<CollisionInterface> collision_{"Collision", "fcl_collision"};
  VFunctionality<MotionPlanningInterface> planner_{"MotionPlanner", "ompl_planning"};
  VSubscriber<manipulation_msgs::ToolMotionCommand> command_{"tool_command", Semantics::queue(8)};
  VSubscriber<manipulation_msgs::JointState> jointState_{"joint_state", Semantics::latest()};
  VPublisher<manipulation_msgs::JointTrajectory> trajectory_{"joint_trajectory"};
  VPublisher<manipulation_msgs::ArmStatus> status_{"arm_status"};
  VPublisher<manipulation_msgs::PlannedTrajectory> planned_{"planned_trajectory"};

  manipulation_msgs::JointState lastJointState_;
  Transform3D here_;  // FK of lastJointState_, from the last plan
  bool haveJointState_ = false;
  // The plans of the last kKeptPlans plan-only commands, oldest first, each until an execute
  // command runs it: several views (or users) may plan at once without taking each other's.
  static constexpr size_t kKeptPlans = 8;
  std::deque<manipulation_msgs::PlannedTrajectory> kept_;
};

}  // namespace star::arm_driver
