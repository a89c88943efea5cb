#pragma once
// TcpViewActivity (sporadic): turns what the driver and its clients say into what a viewer
// draws. joint_state -> joint_states (as is, for robot_state_publisher) and the executed tool
// trace (FK); joint_trajectory -> the planned tool path (FK of every point); tool_command -> the
// goal pose; at setup the robot's URDF and the collision functionality's scene. It publishes
// nothing that the driver reads.
#include <string>
#include <vector>

#include "SceneShapes.hpp"
#include "star/ArmKinematicsInterface.hpp"
#include "star/CollisionInterface.hpp"
#include "star/Component.hpp"
#include "star/manipulation_msgs/JointState.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"
#include "star/manipulation_msgs/ToolMotionCommand.hpp"
#include "star/view_msgs/Path.hpp"
#include "star/view_msgs/PoseStamped.hpp"
#include "star/view_msgs/RobotDescription.hpp"
#include "star/view_msgs/Shapes.hpp"

namespace star::tcp_view {

class TcpViewActivity final : public SporadicActivity {
 public:
  explicit TcpViewActivity(StarComponent& owner);

  // What was shown, for the result line (read after the thread ended).
  size_t plansShown() const { return plansShown_; }
  size_t tracePoints() const { return trace_.poses.size(); }

 protected:
  Status configureHook() override;  // reads the URDF and checks the two functionalities' chains
  Status startHook() override;      // publishes the robot's description and the scene

 private:
  void onJointState();
  void onTrajectory();
  void onToolCommand();

  // The planned tool path, from the poses of a plan (FK of joint_trajectory today; a
  // planned_trajectory that carries its tcp path can hand its poses here as they are).
  void showPlan(const std::vector<Transform3D>& tcpPath);
  void publishScene();
  void publishTrace(double now);
  // `positions` in the kinematics' joint order, from `names` (empty: already in that order).
  Status toKinematicsOrder(const std::vector<std::string>& names, const std::vector<double>& in,
                           std::vector<double>& out) const;
  double now() const { return toSeconds(clock().now()); }

  VProperty<std::string> urdf_{"Urdf", "prob3.urdf", "",
                               "URDF published on robot_description (absolute or on "
                               "STAR_CFG_PATH): the model the kinematics use"};
  VProperty<std::string> frame_{"Frame", "base_link", "",
                                "frame of every pose published: the kinematics' base link"};
  VProperty<double> traceStep_{"TraceStep", 0.002, "m",
                               "the executed trace gets a point when the tool moved this far",
                               valid::inRange(1e-5, 1.0)};
  VProperty<int> tracePoints_{"TracePoints", 5000, "",
                              "longest executed trace; the oldest points go first",
                              valid::inRange(2, 1000000)};
  VProperty<double> tracePeriod_{"TracePeriod", 0.1, "s",
                                 "shortest time between two publications of the growing trace",
                                 valid::inRange(0.0, 10.0)};
  VProperty<double> halfSpaceSide_{"HalfSpaceSide", 1.6, "m",
                                   "side of the square drawn for a half-space of the scene",
                                   valid::inRange(0.01, 100.0)};
  VProperty<std::vector<double>> obstacleColour_{"ObstacleColour",
                                                 {0.9, 0.45, 0.1, 0.6},
                                                 "",
                                                 "r g b a (0..1) of boxes, cylinders, spheres",
                                                 unitColour()};
  VProperty<std::vector<double>> halfSpaceColour_{
      "HalfSpaceColour", {0.55, 0.42, 0.3, 1.0}, "", "r g b a (0..1) of half-spaces", unitColour()};
  static Validator<std::vector<double>> unitColour();

  VFunctionality<ArmKinematicsInterface> kinematics_{"Kinematics", "arm_prob3_kinematics"};
  VFunctionality<CollisionInterface> collision_{"Collision", "fcl_collision"};

  VSubscriber<manipulation_msgs::JointState> jointState_{"joint_state", Semantics::latest()};
  VSubscriber<manipulation_msgs::JointTrajectory> trajectory_{"joint_trajectory",
                                                              Semantics::queue(4)};
  VSubscriber<manipulation_msgs::ToolMotionCommand> command_{"tool_command", Semantics::queue(8)};
  VPublisher<manipulation_msgs::JointState> jointStates_{"joint_states"};
  VPublisher<view_msgs::RobotDescription> description_{"robot_description"};
  VPublisher<view_msgs::Path> plannedPath_{"planned_path"};
  VPublisher<view_msgs::Path> executedPath_{"executed_path"};
  VPublisher<view_msgs::PoseStamped> goal_{"goal_pose"};
  VPublisher<view_msgs::Shapes> scene_{"scene_shapes"};

  std::string urdfText_;
  const Functionality* shownCollision_ = nullptr;  // whose scene was published last
  manipulation_msgs::JointState state_;
  manipulation_msgs::JointTrajectory plan_;
  manipulation_msgs::ToolMotionCommand commandIn_;
  std::vector<double> q_;  // scratch, kinematics order
  Transform3D tcp_;
  view_msgs::Path planPath_, trace_;
  view_msgs::Shapes shapes_;
  bool traceChanged_ = false;
  double lastTracePublish_ = -1e300;
  size_t plansShown_ = 0;
  std::string lastStateProblem_;  // logged once per kind of bad joint state
};

}  // namespace star::tcp_view
