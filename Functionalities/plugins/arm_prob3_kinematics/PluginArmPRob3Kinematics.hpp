#pragma once
// PluginArmPRob3Kinematics: the P-Rob 3's kinematics over Orocos KDL, from its URDF.
// FK: ChainFkSolverPos_recursive. IK: ChainIkSolverPos_NR_JL with ChainIkSolverVel_pinv.
// Lines: KDL::Path_Line through the shared LinePlanner.
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include <memory>

#include "star/ArmKinematicsInterface.hpp"
#include "star/kinematics/LinePlanner.hpp"

namespace star {

// The chain and limits read from a URDF; also used by tests and the tool.
struct UrdfChain {
  KDL::Chain chain;
  std::vector<std::string> jointNames;
  std::vector<double> lower, upper, maxVelocity;
};
Expected<UrdfChain> loadChainFromUrdf(const std::string& urdfPath, const std::string& baseLink,
                                      const std::string& tipLink);

class PluginArmPRob3Kinematics final : public ArmKinematicsInterface,
                                       public kinematics::ChainSolver {
 public:
  PluginArmPRob3Kinematics();

  const std::vector<std::string>& jointNames() const override { return names_; }
  const JointLimits& limits() const override { return limits_; }

  KinematicsResult computeDirectKinematics(const std::vector<double>& jointState,
                                           Transform3D& toolPose) override;
  KinematicsResult computeInverseKinematics(const Transform3D& toolPose,
                                            std::vector<double>& jointState) override;
  KinematicsResult computeInverseKinematics(const Transform3D& toolPose,
                                            std::vector<double>& jointState,
                                            const std::vector<double>& jointInit) override;
  LinearTrajectoryResult computeLinearTrajectory(
      const Transform3D& start, const Transform3D& end,
      manipulation_msgs::JointTrajectory& trajectory,
      const std::vector<double>& lastJointState) override;

 protected:
  Status setup() override;

  // ChainSolver, for the LinePlanner.
  void fk(const KDL::JntArray& q, KDL::Frame& pose) override;
  KinematicsResult ik(const KDL::Frame& pose, const KDL::JntArray& seed, KDL::JntArray& q,
                      bool precise) override;

 private:
  VProperty<std::string> urdf_{"Urdf", "prob3.urdf", "",
                               "URDF file, absolute or found on STAR_CFG_PATH"};
  VProperty<std::string> baseLink_{"BaseLink", "base_link", "", "first link of the chain"};
  VProperty<std::string> tipLink_{"TipLink", "tcp_link", "", "last link of the chain (the tool)"};
  VProperty<int> maxIterations_{"MaxIterations", 1000, "", "NR_JL iteration bound",
                                valid::inRange(1, 1000000)};
  VProperty<double> epsilon_{"Epsilon", 1e-5, "m, rad",
                             "NR_JL convergence tolerance per twist "
                             "component",
                             valid::inRange(1e-15, 0.01)};
  VProperty<double> goalEpsilon_{"GoalEpsilon", 1e-9, "m, rad",
                                 "tolerance for a line's last waypoint, so that the goal is "
                                 "reached exactly",
                                 valid::inRange(1e-15, 0.01)};
  VProperty<double> eqRadius_{"EqRadius", 0.2, "m/rad",
                              "equivalent radius: how much path length one radian of tool "
                              "rotation counts for",
                              valid::inRange(1e-4, 10.0)};
  VProperty<double> pathStep_{"PathStep", 0.001, "m", "distance between waypoints",
                              valid::inRange(1e-5, 0.1)};
  VProperty<double> rotationStep_{"RotationStep", 0.01, "rad", "rotation between waypoints",
                                  valid::inRange(1e-5, 0.5)};
  VProperty<double> pathTolerance_{"PathTolerance", 0.001, "m",
                                   "largest distance of a point or a joint-space midpoint from "
                                   "the line",
                                   valid::inRange(1e-7, 0.1)};
  VProperty<double> rotationTolerance_{"RotationTolerance", 0.01, "rad",
                                       "largest orientation error of a point or a midpoint",
                                       valid::inRange(1e-7, 1.0)};
  VProperty<int> maxRestarts_{"MaxRestarts", 10, "", "attempts with a perturbed first seed",
                              valid::inRange(0, 1000)};
  VProperty<double> restartPerturbation_{"RestartPerturbation", 0.05, "rad",
                                         "seed change per restart", valid::inRange(0.0, 1.0)};
  VProperty<int> maxSubdivisions_{"MaxSubdivisions", 4, "",
                                  "halvings of a step before it counts as discontinuous",
                                  valid::inRange(0, 20)};
  VProperty<double> maxToolSpeed_{"MaxToolSpeed", 0.25, "m/s", "tool speed along the line",
                                  valid::inRange(1e-4, 5.0)};
  VProperty<double> maxToolAcceleration_{"MaxToolAcceleration", 0.5, "m/s^2",
                                         "tool acceleration along the line",
                                         valid::inRange(1e-4, 50.0)};
  VProperty<double> limitMargin_{"LimitMargin", 0.8, "",
                                 "fraction of the joint velocity and acceleration limits a line "
                                 "may use; the rest is headroom for tracking",
                                 valid::inRange(0.05, 1.0)};
  VProperty<std::vector<double>> jointAcceleration_{
      "JointAccelerationLimits",
      {2.61799, 2.61799, 4.36332, 3.49066, 3.49066, 6.98132},
      "rad/s^2",
      "per joint, base to tip (URDF has none; values from prob3.md)"};

  std::vector<std::string> names_;
  JointLimits limits_;
  KDL::Chain chain_;
  KDL::JntArray qMin_, qMax_, seed_, out_;
  KDL::Frame frame_;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk_;
  std::unique_ptr<KDL::ChainIkSolverVel_pinv> ikVel_;
  std::unique_ptr<KDL::ChainIkSolverPos_NR_JL> ik_, ikPrecise_;
  std::unique_ptr<kinematics::LinePlanner> planner_;
};

}  // namespace star
