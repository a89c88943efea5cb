#pragma once
// ToolControlActivity (sporadic): keeps the last joint_state; on each tool_command it computes
// where the tool is (FK), then a straight line (LINEAR) or a joint-space move to the IK of the
// target (JOINT), and publishes it on joint_trajectory, or says on arm_status why not and
// sends nothing.
#include "star/ArmKinematicsInterface.hpp"
#include "star/CollisionInterface.hpp"
#include "star/Component.hpp"
#include "star/manipulation_msgs/ArmStatus.hpp"
#include "star/manipulation_msgs/JointState.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"
#include "star/manipulation_msgs/ToolMotionCommand.hpp"

namespace star::arm_driver {

class ToolControlActivity final : public SporadicActivity {
 public:
  explicit ToolControlActivity(StarComponent& owner);

 protected:
  Status init() override;  // the collision model's chain must be the kinematics'

 private:
  void onToolCommand();
  // Empty on success; else why no trajectory was made.
  std::string plan(const manipulation_msgs::ToolMotionCommand& cmd,
                   manipulation_msgs::JointTrajectory& out);

  VProperty<double> staleAfter_{"JointStateTimeout", 0.5, "s",
                                "a joint state older than this is stale: no motion is planned",
                                valid::inRange(0.001, 60.0)};
  VProperty<double> jointMotionStep_{"JointMotionStep", 0.01, "s",
                                     "time between the points of a JOINT motion",
                                     valid::inRange(0.001, 1.0)};

  VProperty<double> limitMargin_{"LimitMargin", 0.8, "",
                                 "fraction of the joint limits a JOINT motion may use; the rest "
                                 "is headroom for tracking",
                                 valid::inRange(0.05, 1.0)};
  VFunctionality<ArmKinematicsInterface> kinematics_{"Kinematics", "arm_prob3_kinematics"};
  VFunctionality<CollisionInterface> collision_{"Collision", "fcl_collision"};
  VSubscriber<manipulation_msgs::ToolMotionCommand> command_{"tool_command", Semantics::queue(8)};
  VSubscriber<manipulation_msgs::JointState> jointState_{"joint_state", Semantics::latest()};
  VPublisher<manipulation_msgs::JointTrajectory> trajectory_{"joint_trajectory"};
  VPublisher<manipulation_msgs::ArmStatus> status_{"arm_status"};

  manipulation_msgs::JointState lastJointState_;
  bool haveJointState_ = false;
};

}  // namespace star::arm_driver
