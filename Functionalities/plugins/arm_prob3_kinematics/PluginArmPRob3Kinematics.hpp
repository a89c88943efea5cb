#pragma once
// PluginArmPRob3Kinematics: the P-Rob 3's kinematics over Orocos KDL, from its URDF.
// FK: ChainFkSolverPos_recursive. IK: ChainIkSolverPos_NR_JL with ChainIkSolverVel_pinv.
// Lines: KDL::Path_Line through the shared LinePlanner.
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <memory>

#include "star/ArmKinematicsInterface.hpp"
#include "star/kdl_chain/ChainProperties.hpp"
#include "star/kdl_chain/KdlFrames.hpp"
#include "star/planning/LinePlanner.hpp"
#include "star/planning/LineProperties.hpp"

namespace star {

class PluginArmPRob3Kinematics final : public ArmKinematicsInterface, public planning::ChainSolver {
 public:
  PluginArmPRob3Kinematics();

  const std::vector<std::string>& jointNames() const override { return names_; }
  const JointLimits& limits() const override { return limits_; }
  double limitMargin() const override { return lineProps_.limitMargin(); }

  KinematicsResult computeDirectKinematics(const std::vector<double>& jointState,
                                           Transform3D& toolPose) override;
  using ArmKinematicsInterface::computeInverseKinematics;
  KinematicsResult computeInverseKinematics(const Transform3D& toolPose,
                                            std::vector<double>& jointState,
                                            const std::vector<double>& jointInit) override;
  LinearTrajectoryResult computeLinearTrajectory(
      const Transform3D& start, const Transform3D& end,
      manipulation_msgs::JointTrajectory& trajectory,
      const std::vector<double>& lastJointState) override;
  // ChainJntToJacSolver: the reference point is the tip, the frame the base, as ToolJacobian.
  KinematicsResult computeJacobian(const std::vector<double>& jointState,
                                   ToolJacobian& jacobian) override;

 protected:
  Status configureHook() override;

  // ChainSolver, for the LinePlanner.
  void fk(const double* q, Transform3D& pose) override;
  KinematicsResult ik(const Transform3D& pose, const double* seed, double* q,
                      bool precise) override;

 private:
  kinematics::ChainProperties chainProps_;
  planning::LineProperties lineProps_;
  VProperty<int> maxIterations_{"MaxIterations", 1000, "", "NR_JL iteration bound",
                                valid::inRange(1, 1000000)};
  VProperty<double> epsilon_{"Epsilon", 1e-5, "m, rad",
                             "IK tolerance: largest position error (m) and rotation error (rad) "
                             "of an answer",
                             valid::inRange(1e-15, 0.01)};
  VProperty<double> goalEpsilon_{"GoalEpsilon", 1e-9, "m, rad",
                                 "tolerance for a line's last waypoint, so that the goal is "
                                 "reached exactly",
                                 valid::inRange(1e-15, 0.01)};

  std::vector<std::string> names_;
  JointLimits limits_;
  KDL::Chain chain_;
  // NR_JL from seed_ into out_ (both checked and in range).
  KinematicsResult solve(const KDL::Frame& pose, bool precise);

  KDL::JntArray qMin_, qMax_, seed_, out_;
  KDL::Frame frame_;
  KDL::Jacobian kdlJacobian_;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk_;
  std::unique_ptr<KDL::ChainJntToJacSolver> jacobian_;
  std::unique_ptr<KDL::ChainIkSolverVel_pinv> ikVel_;
  std::unique_ptr<KDL::ChainIkSolverPos_NR_JL> ik_, ikPrecise_;
  std::unique_ptr<planning::LinePlanner> planner_;
};

}  // namespace star
