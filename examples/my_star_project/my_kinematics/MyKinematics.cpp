// my_kinematics: the P-Rob 3's kinematics with KDL's Levenberg-Marquardt solver
// (ChainIkSolverPos_LMA), which has no joint limits of its own: an answer outside them is
// refused. Straight lines follow the shared rules (star::planning::LinePlanner).
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>

#include <algorithm>
#include <memory>

#include "star/ArmKinematicsInterface.hpp"
#include "star/Plugin.hpp"
#include "star/kdl_chain/ChainProperties.hpp"
#include "star/kdl_chain/KdlFrames.hpp"
#include "star/planning/LinePlanner.hpp"
#include "star/planning/LineProperties.hpp"

namespace my {

using star::KinematicsResult;
using star::KinematicsStatus;

class MyKinematics final : public star::ArmKinematicsInterface, public star::planning::ChainSolver {
 public:
  MyKinematics() {
    chain_.addTo(properties());
    line_.addTo(properties());
    registerProperty(maxIterations_, epsilon_, goalEpsilon_);
  }

  const std::vector<std::string>& jointNames() const override { return names_; }
  const star::JointLimits& limits() const override { return limits_; }
  double limitMargin() const override { return line_.limitMargin(); }

  KinematicsResult computeDirectKinematics(const std::vector<double>& q,
                                           star::Transform3D& pose) override {
    if (star::Status bad = star::checkJointValues(q, jointCount(), "joint state"); !bad)
      return KinematicsResult::failure(KinematicsStatus::InvalidInput, bad.message());
    fk(q.data(), pose);
    return KinematicsResult::success();
  }

  // The zero-seed overload (the arm upright) comes from the base class.
  using star::ArmKinematicsInterface::computeInverseKinematics;
  KinematicsResult computeInverseKinematics(const star::Transform3D& pose, std::vector<double>& q,
                                            const std::vector<double>& seed) override {
    if (!pose.isFinite())
      return KinematicsResult::failure(KinematicsStatus::InvalidInput, "tool pose is not finite");
    if (star::Status bad = star::checkJointValues(seed, jointCount(), "seed"); !bad)
      return KinematicsResult::failure(KinematicsStatus::InvalidInput, bad.message());
    std::vector<double> clamped(seed.size());
    for (size_t j = 0; j < seed.size(); ++j)
      clamped[j] = std::clamp(seed[j], limits_.lower[j], limits_.upper[j]);
    std::vector<double> answer(seed.size());
    KinematicsResult r = ik(pose, clamped.data(), answer.data(), false);
    if (r.ok()) q = answer;
    return r;
  }

  star::LinearTrajectoryResult computeLinearTrajectory(
      const star::Transform3D& start, const star::Transform3D& end,
      star::manipulation_msgs::JointTrajectory& trajectory,
      const std::vector<double>& lastJointState) override {
    return planner_->plan(start, end, trajectory, lastJointState);
  }

 protected:
  // Reads the properties: the cfg and --set have been applied by now.
  star::Status configureHook() override {
    auto loaded = star::kinematics::loadChain(chain_, names_, limits_);
    if (!loaded) return loaded.status();
    kdlChain_ = loaded.value().chain;
    const unsigned n = kdlChain_.getNrOfJoints();
    q_.resize(n);
    seed_.resize(n);
    fk_ = std::make_unique<KDL::ChainFkSolverPos_recursive>(kdlChain_);
    ik_ = std::make_unique<KDL::ChainIkSolverPos_LMA>(kdlChain_, epsilon_(), maxIterations_());
    ikGoal_ =
        std::make_unique<KDL::ChainIkSolverPos_LMA>(kdlChain_, goalEpsilon_(), maxIterations_());
    planner_ = std::make_unique<star::planning::LinePlanner>(*this, limits_, names_);
    planner_->setSettings(line_.settings());
    logger()->info("Levenberg-Marquardt IK on {} joints from {}", n, chain_.urdf());
    return star::Status::Ok();
  }

  // The line planner's seam: plain arrays and Transform3D; KDL's types stay in here.
  void fk(const double* q, star::Transform3D& pose) override {
    std::copy(q, q + q_.rows(), q_.data.data());
    fk_->JntToCart(q_, frame_);
    pose = star::kinematics::fromKdl(frame_);
  }

  KinematicsResult ik(const star::Transform3D& pose, const double* seed, double* q,
                      bool precise) override {
    KDL::ChainIkSolverPos_LMA& solver = precise ? *ikGoal_ : *ik_;
    const double eps = precise ? goalEpsilon_() : epsilon_();
    std::copy(seed, seed + seed_.rows(), seed_.data.data());
    // LMA also stops when its steps become too small; the answer counts if it is close enough.
    if (solver.CartToJnt(seed_, star::kinematics::toKdl(pose), q_) < 0 &&
        (solver.lastTransDiff > eps || solver.lastRotDiff > eps))
      return KinematicsResult::failure(KinematicsStatus::DidNotConverge,
                                       "LMA stopped " + std::to_string(solver.lastTransDiff) +
                                           " m and " + std::to_string(solver.lastRotDiff) +
                                           " rad from the pose");
    for (unsigned j = 0; j < q_.rows(); ++j)
      if (q_(j) < limits_.lower[j] || q_(j) > limits_.upper[j])
        return KinematicsResult::failure(KinematicsStatus::NoSolutionWithinLimits,
                                         "LMA's answer puts " + names_[j] + " at " +
                                             std::to_string(q_(j)) + " rad, outside its limits");
    std::copy(q_.data.data(), q_.data.data() + q_.rows(), q);
    return KinematicsResult::success();
  }

 private:
  star::kinematics::ChainProperties chain_;
  star::planning::LineProperties line_;
  star::VProperty<int> maxIterations_{"MaxIterations", 500, "", "LMA iteration bound",
                                      star::valid::inRange(1, 100000)};
  star::VProperty<double> epsilon_{"Epsilon", 1e-5, "m, rad", "IK tolerance",
                                   star::valid::inRange(1e-12, 0.01)};
  star::VProperty<double> goalEpsilon_{"GoalEpsilon", 1e-8, "m, rad",
                                       "tolerance for a line's last waypoint",
                                       star::valid::inRange(1e-12, 0.01)};
  std::vector<std::string> names_;
  star::JointLimits limits_;
  KDL::Chain kdlChain_;
  KDL::JntArray q_, seed_;
  KDL::Frame frame_;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk_;
  std::unique_ptr<KDL::ChainIkSolverPos_LMA> ik_, ikGoal_;
  std::unique_ptr<star::planning::LinePlanner> planner_;
};

}  // namespace my

STAR_EXPORT_PLUGIN(my::MyKinematics, star::ArmKinematicsInterface)
