#include "PluginArmPRob3Kinematics.hpp"

#include <urdf_parser/urdf_parser.h>
#include <kdl_parser/kdl_parser.hpp>

#include <cmath>
#include <sstream>

#include "star/Config.hpp"
#include "star/Plugin.hpp"

namespace star {

Expected<UrdfChain> loadChainFromUrdf(const std::string& urdfPath, const std::string& baseLink,
                                      const std::string& tipLink) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(urdfPath);
  if (!model)
    return Status::Failure("URDF " + urdfPath +
                           ": urdfdom could not parse it (see its message above)");
  KDL::Tree tree;
  if (!kdl_parser::treeFromUrdfModel(*model, tree))
    return Status::Failure("URDF " + urdfPath + ": kdl_parser could not build a KDL tree");
  UrdfChain out;
  if (!tree.getChain(baseLink, tipLink, out.chain)) {
    std::string links;
    for (const auto& [name, link] : model->links_) links += (links.empty() ? "" : ", ") + name;
    return Status::Failure("URDF " + urdfPath + ": no chain from '" + baseLink + "' to '" +
                           tipLink + "' (links: " + links + ")");
  }
  for (const KDL::Segment& seg : out.chain.segments) {
    const KDL::Joint& j = seg.getJoint();
    if (j.getType() == KDL::Joint::Fixed) continue;
    urdf::JointConstSharedPtr uj = model->getJoint(j.getName());
    if (!uj || !uj->limits)
      return Status::Failure("URDF " + urdfPath + ": joint '" + j.getName() + "' has no <limit>");
    if (uj->type == urdf::Joint::CONTINUOUS)
      return Status::Failure("URDF " + urdfPath + ": joint '" + j.getName() +
                             "' is continuous; this plugin needs position limits");
    if (!(uj->limits->velocity > 0))
      return Status::Failure("URDF " + urdfPath + ": joint '" + j.getName() +
                             "' has no velocity limit");
    if (!(uj->limits->lower < uj->limits->upper))
      return Status::Failure("URDF " + urdfPath + ": joint '" + j.getName() +
                             "' has lower >= upper limit");
    out.jointNames.push_back(j.getName());
    out.lower.push_back(uj->limits->lower);
    out.upper.push_back(uj->limits->upper);
    out.maxVelocity.push_back(uj->limits->velocity);
  }
  if (out.jointNames.empty())
    return Status::Failure("URDF " + urdfPath + ": the chain from '" + baseLink + "' to '" +
                           tipLink + "' has no movable joint");
  return out;
}

PluginArmPRob3Kinematics::PluginArmPRob3Kinematics() {
  registerProperty(urdf_);
  registerProperty(baseLink_);
  registerProperty(tipLink_);
  registerProperty(maxIterations_);
  registerProperty(epsilon_);
  registerProperty(goalEpsilon_);
  registerProperty(eqRadius_);
  registerProperty(pathStep_);
  registerProperty(rotationStep_);
  registerProperty(pathTolerance_);
  registerProperty(rotationTolerance_);
  registerProperty(maxRestarts_);
  registerProperty(restartPerturbation_);
  registerProperty(maxSubdivisions_);
  registerProperty(maxToolSpeed_);
  registerProperty(maxToolAcceleration_);
  registerProperty(limitMargin_);
  registerProperty(jointAcceleration_);
}

Status PluginArmPRob3Kinematics::setup() {
  auto path = findConfigFile(urdf_());
  if (!path) return Status::Failure("property Urdf: " + path.reason());
  auto loaded = loadChainFromUrdf(path.value(), baseLink_(), tipLink_());
  if (!loaded) return loaded.status();
  UrdfChain& c = loaded.value();
  const size_t n = c.jointNames.size();
  if (jointAcceleration_().size() != n)
    return Status::Failure("property JointAccelerationLimits has " +
                           std::to_string(jointAcceleration_().size()) + " values, the chain has " +
                           std::to_string(n) + " joints");
  for (double a : jointAcceleration_())
    if (!(a > 0)) return Status::Failure("property JointAccelerationLimits: values must be > 0");
  chain_ = c.chain;
  names_ = c.jointNames;
  limits_ = JointLimits{c.lower, c.upper, c.maxVelocity, jointAcceleration_()};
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
  ikVel_ = std::make_unique<KDL::ChainIkSolverVel_pinv>(chain_);
  // NR_JL tests each twist component against eps; dividing by sqrt(3) makes Epsilon a bound
  // on the norm of the position error (m) and of the rotation error (rad).
  const double perComponent = 1.0 / std::sqrt(3.0);
  const auto iterations = static_cast<unsigned>(maxIterations_());
  ik_ = std::make_unique<KDL::ChainIkSolverPos_NR_JL>(chain_, qMin_, qMax_, *fk_, *ikVel_,
                                                      iterations, epsilon_() * perComponent);
  ikPrecise_ = std::make_unique<KDL::ChainIkSolverPos_NR_JL>(
      chain_, qMin_, qMax_, *fk_, *ikVel_, iterations, goalEpsilon_() * perComponent);
  planner_ = std::make_unique<kinematics::LinePlanner>(*this, limits_, names_);
  kinematics::LinePlannerSettings s;
  s.pathStep = pathStep_();
  s.rotationStep = rotationStep_();
  s.eqRadius = eqRadius_();
  s.pathTolerance = pathTolerance_();
  s.rotationTolerance = rotationTolerance_();
  s.maxRestarts = maxRestarts_();
  s.restartPerturbation = restartPerturbation_();
  s.maxSubdivisions = maxSubdivisions_();
  s.maxToolSpeed = maxToolSpeed_();
  s.maxToolAcceleration = maxToolAcceleration_();
  s.limitMargin = limitMargin_();
  planner_->setSettings(s);
  if (logger())
    logger()->info("KDL chain {} -> {} from {}: {} joints", baseLink_(), tipLink_(), path.value(),
                   n);
  return Status::Ok();
}

void PluginArmPRob3Kinematics::fk(const KDL::JntArray& q, KDL::Frame& pose) {
  fk_->JntToCart(q, pose);
}

KinematicsResult PluginArmPRob3Kinematics::ik(const KDL::Frame& pose, const KDL::JntArray& seed,
                                              KDL::JntArray& q, bool precise) {
  KDL::ChainIkSolverPos_NR_JL& solver = precise ? *ikPrecise_ : *ik_;
  const int rc = solver.CartToJnt(seed, pose, q);
  if (rc >= 0) return KinematicsResult::success();
  if (rc == KDL::SolverI::E_MAX_ITERATIONS_EXCEEDED) {
    std::ostringstream os;
    os << "NR_JL did not converge in " << maxIterations_()
       << " iterations (the pose may be out of reach, or need joints beyond their limits)";
    return KinematicsResult::failure(KinematicsStatus::DidNotConverge, os.str());
  }
  return KinematicsResult::failure(KinematicsStatus::DidNotConverge,
                                   std::string("NR_JL failed: ") + solver.strError(rc));
}

KinematicsResult PluginArmPRob3Kinematics::computeDirectKinematics(
    const std::vector<double>& jointState, Transform3D& toolPose) {
  if (!fk_) return KinematicsResult::failure(KinematicsStatus::InvalidInput, "not set up");
  if (std::string bad = kinematics::checkJoints(jointState, limits_, "joint state", INFINITY);
      !bad.empty())
    return KinematicsResult::failure(KinematicsStatus::InvalidInput, bad);
  for (unsigned j = 0; j < seed_.rows(); ++j) seed_(j) = jointState[j];
  fk_->JntToCart(seed_, frame_);
  toolPose = kinematics::fromKdl(frame_);
  return KinematicsResult::success();
}

KinematicsResult PluginArmPRob3Kinematics::computeInverseKinematics(
    const Transform3D& toolPose, std::vector<double>& jointState) {
  // Seed: all zeros, the arm upright. Built without allocating: the output doubles as input.
  jointState.assign(names_.size(), 0.0);
  return computeInverseKinematics(toolPose, jointState, jointState);
}

KinematicsResult PluginArmPRob3Kinematics::computeInverseKinematics(
    const Transform3D& toolPose, std::vector<double>& jointState,
    const std::vector<double>& jointInit) {
  if (!ik_) return KinematicsResult::failure(KinematicsStatus::InvalidInput, "not set up");
  if (!toolPose.isFinite())
    return KinematicsResult::failure(KinematicsStatus::InvalidInput, "tool pose is not finite");
  if (std::string bad = kinematics::checkJoints(jointInit, limits_, "seed"); !bad.empty())
    return KinematicsResult::failure(KinematicsStatus::InvalidInput, bad);
  for (unsigned j = 0; j < seed_.rows(); ++j) seed_(j) = jointInit[j];
  KinematicsResult r = ik(kinematics::toKdl(toolPose), seed_, out_, false);
  if (!r.ok()) return r;
  jointState.resize(names_.size());
  for (unsigned j = 0; j < out_.rows(); ++j) jointState[j] = out_(j);
  return r;
}

LinearTrajectoryResult PluginArmPRob3Kinematics::computeLinearTrajectory(
    const Transform3D& start, const Transform3D& end,
    manipulation_msgs::JointTrajectory& trajectory, const std::vector<double>& lastJointState) {
  if (!planner_) {
    LinearTrajectoryResult r;
    r.status = KinematicsStatus::InvalidInput;
    r.message = "not set up";
    return r;
  }
  return planner_->plan(start, end, trajectory, lastJointState);
}

}  // namespace star

STAR_EXPORT_PLUGIN(star::PluginArmPRob3Kinematics, star::ArmKinematicsInterface)
