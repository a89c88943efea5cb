#include "PluginArmPRob3Kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "star/Config.hpp"
#include "star/Plugin.hpp"

namespace star {

PluginArmPRob3Kinematics::PluginArmPRob3Kinematics() {
  chainProps_.addTo(properties());
  registerProperty(maxIterations_, epsilon_, goalEpsilon_);
  lineProps_.addTo(properties());
}

Status PluginArmPRob3Kinematics::configureHook() {
  auto loaded = kinematics::loadChain(chainProps_, names_, limits_);
  if (!loaded) return loaded.status();
  const kinematics::UrdfChain& c = loaded.value();
  const size_t n = names_.size();
  chain_ = c.chain;
  const auto nj = static_cast<unsigned>(n);
  qMin_.resize(nj);
  qMax_.resize(nj);
  seed_.resize(nj);
  out_.resize(nj);
  for (unsigned j = 0; j < nj; ++j) {
    qMin_(j) = c.lower[j];
    qMax_(j) = c.upper[j];
  }
  fk_ = std::make_unique<KDL::ChainFkSolverPos_recursive>(chain_);
  jacobian_ = std::make_unique<KDL::ChainJntToJacSolver>(chain_);
  kdlJacobian_.resize(nj);
  ikVel_ = std::make_unique<KDL::ChainIkSolverVel_pinv>(chain_);
  // NR_JL tests each twist component against eps; dividing by sqrt(3) makes Epsilon a bound
  // on the norm of the position error (m) and of the rotation error (rad).
  const double perComponent = 1.0 / std::sqrt(3.0);
  const auto iterations = static_cast<unsigned>(maxIterations_());
  ik_ = std::make_unique<KDL::ChainIkSolverPos_NR_JL>(chain_, qMin_, qMax_, *fk_, *ikVel_,
                                                      iterations, epsilon_() * perComponent);
  ikPrecise_ = std::make_unique<KDL::ChainIkSolverPos_NR_JL>(
      chain_, qMin_, qMax_, *fk_, *ikVel_, iterations, goalEpsilon_() * perComponent);
  planner_ = std::make_unique<planning::LinePlanner>(*this, limits_, names_);
  planner_->setSettings(lineProps_.settings());
  if (logger())
    logger()->info("KDL chain {} -> {} from {}: {} joints", chainProps_.baseLink(),
                   chainProps_.tipLink(), chainProps_.urdf(), n);
  return Status::Ok();
}

void PluginArmPRob3Kinematics::fk(const double* q, Transform3D& pose) {
  for (unsigned j = 0; j < seed_.rows(); ++j) seed_(j) = q[j];
  fk_->JntToCart(seed_, frame_);
  pose = kinematics::fromKdl(frame_);
}

KinematicsResult PluginArmPRob3Kinematics::ik(const Transform3D& pose, const double* seed,
                                              double* q, bool precise) {
  for (unsigned j = 0; j < seed_.rows(); ++j) seed_(j) = seed[j];
  KinematicsResult r = solve(kinematics::toKdl(pose), precise);
  if (r.ok())
    for (unsigned j = 0; j < out_.rows(); ++j) q[j] = out_(j);
  return r;
}

KinematicsResult PluginArmPRob3Kinematics::solve(const KDL::Frame& pose, bool precise) {
  KDL::ChainIkSolverPos_NR_JL& solver = precise ? *ikPrecise_ : *ik_;
  const int rc = solver.CartToJnt(seed_, pose, out_);
  if (rc >= 0) return KinematicsResult::success();
  if (rc == KDL::SolverI::E_MAX_ITERATIONS_EXCEEDED) {
    const bool zeroSeed = std::all_of(seed_.data.data(), seed_.data.data() + seed_.rows(),
                                      [](double v) { return v == 0.0; });
    std::ostringstream os;
    os << "NR_JL did not converge in " << maxIterations_() << " iterations";
    // From the upright arm NR_JL often fails for poses well within reach: say that, rather
    // than suggest the pose is out of reach.
    if (zeroSeed)
      os << " from the zero seed (arm upright), a weak start for poses far from it; the pose may "
            "still be reachable: give a seed near the goal, or use the closed-form plugin";
    else
      os << " (the pose may be out of reach, or need joints beyond their limits)";
    return KinematicsResult::failure(KinematicsStatus::DidNotConverge, os.str());
  }
  return KinematicsResult::failure(KinematicsStatus::DidNotConverge,
                                   std::string("NR_JL failed: ") + solver.strError(rc));
}

KinematicsResult PluginArmPRob3Kinematics::computeDirectKinematics(
    const std::vector<double>& jointState, Transform3D& toolPose) {
  if (!fk_) return KinematicsResult::failure(KinematicsStatus::InvalidInput, "not set up");
  if (star::Status bad = star::checkJointValues(jointState, jointCount(), "joint state"); !bad)
    return KinematicsResult::failure(KinematicsStatus::InvalidInput, bad.message());
  for (unsigned j = 0; j < seed_.rows(); ++j) seed_(j) = jointState[j];
  fk_->JntToCart(seed_, frame_);
  toolPose = kinematics::fromKdl(frame_);
  return KinematicsResult::success();
}

KinematicsResult PluginArmPRob3Kinematics::computeInverseKinematics(
    const Transform3D& toolPose, std::vector<double>& jointState,
    const std::vector<double>& jointInit) {
  if (!ik_) return KinematicsResult::failure(KinematicsStatus::InvalidInput, "not set up");
  if (!toolPose.isFinite())
    return KinematicsResult::failure(KinematicsStatus::InvalidInput, "tool pose is not finite");
  // A seed is a hint, not where the arm is: one outside the limits (a measured state a hair
  // beyond them, say) is clamped into them, as TRAC-IK does. Only its size and finiteness
  // are errors.
  if (star::Status bad = star::checkJointValues(jointInit, jointCount(), "seed"); !bad)
    return KinematicsResult::failure(KinematicsStatus::InvalidInput, bad.message());
  for (unsigned j = 0; j < seed_.rows(); ++j)
    seed_(j) = std::clamp(jointInit[j], limits_.lower[j], limits_.upper[j]);
  KinematicsResult r = solve(kinematics::toKdl(toolPose), false);
  if (!r.ok()) return r;
  jointState.resize(names_.size());
  for (unsigned j = 0; j < out_.rows(); ++j) jointState[j] = out_(j);
  return r;
}

KinematicsResult PluginArmPRob3Kinematics::computeJacobian(const std::vector<double>& jointState,
                                                           ToolJacobian& jacobian) {
  if (!jacobian_) return KinematicsResult::failure(KinematicsStatus::InvalidInput, "not set up");
  if (star::Status bad = star::checkJointValues(jointState, jointCount(), "jacobian"); !bad)
    return KinematicsResult::failure(KinematicsStatus::InvalidInput, bad.message());
  for (unsigned j = 0; j < seed_.rows(); ++j) seed_(j) = jointState[j];
  if (const int rc = jacobian_->JntToJac(seed_, kdlJacobian_); rc < 0)
    return KinematicsResult::failure(
        KinematicsStatus::InvalidInput,
        std::string("ChainJntToJacSolver failed: ") + jacobian_->strError(rc));
  jacobian.reset(jointCount());
  for (unsigned j = 0; j < seed_.rows(); ++j)
    for (unsigned i = 0; i < ToolJacobian::kRows; ++i) jacobian(i, j) = kdlJacobian_(i, j);
  return KinematicsResult::success();
}

LinearTrajectoryResult PluginArmPRob3Kinematics::computeLinearTrajectory(
    const Transform3D& start, const Transform3D& end,
    manipulation_msgs::JointTrajectory& trajectory, const std::vector<double>& lastJointState) {
  if (!planner_) {
    LinearTrajectoryResult r;
    r.code = KinematicsStatus::InvalidInput;
    r.message = "not set up";
    return r;
  }
  return planner_->plan(start, end, trajectory, lastJointState);
}

}  // namespace star

STAR_EXPORT_PLUGIN(star::PluginArmPRob3Kinematics, star::ArmKinematicsInterface)
