// PluginArmPRob3AnalyticKinematics: closed-form kinematics of the P-Rob 3 (spherical wrist,
// ortho-parallel base), its parameters derived from the same URDF as the KDL plugin. IK gives
// every solution within the joint limits; lines follow the branch of lastJointState.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "Prob3Geometry.hpp"
#include "star/ArmKinematicsInterface.hpp"
#include "star/Config.hpp"
#include "star/Plugin.hpp"
#include "star/kdl_chain/ChainProperties.hpp"
#include "star/planning/LineProperties.hpp"

namespace star {

namespace {

const char* describe(const analytic::Branch& b) {
  static const char* names[8] = {
      "shoulder front, elbow +, wrist +", "shoulder front, elbow +, wrist -",
      "shoulder front, elbow -, wrist +", "shoulder front, elbow -, wrist -",
      "shoulder back, elbow +, wrist +",  "shoulder back, elbow +, wrist -",
      "shoulder back, elbow -, wrist +",  "shoulder back, elbow -, wrist -"};
  return names[(b.shoulderBack ? 4 : 0) + (b.elbowNegative ? 2 : 0) + (b.wristNegative ? 1 : 0)];
}

}  // namespace

class PluginArmPRob3AnalyticKinematics final : public ArmKinematicsInterface,
                                               public planning::ChainSolver {
 public:
  PluginArmPRob3AnalyticKinematics() {
    chainProps_.addTo(properties());
    lineProps_.addTo(properties());
  }

  const std::vector<std::string>& jointNames() const override { return names_; }
  const JointLimits& limits() const override { return limits_; }
  double limitMargin() const override { return lineProps_.limitMargin(); }

  KinematicsResult computeDirectKinematics(const std::vector<double>& q,
                                           Transform3D& pose) override {
    if (star::Status bad = star::checkJointValues(q, jointCount(), "joint state"); !bad)
      return KinematicsResult::failure(KinematicsStatus::InvalidInput, bad.message());
    pose = analytic::forward(params_, toJoints(q.data()));
    return KinematicsResult::success();
  }

  KinematicsResult computeJacobian(const std::vector<double>& q, ToolJacobian& out) override {
    if (star::Status bad = star::checkJointValues(q, jointCount(), "jacobian"); !bad)
      return KinematicsResult::failure(KinematicsStatus::InvalidInput, bad.message());
    const analytic::Jacobian j = analytic::jacobian(params_, toJoints(q.data()));
    out.reset(6);
    for (size_t c = 0; c < 6; ++c)
      for (size_t r = 0; r < 6; ++r) out(r, c) = j[c * 6 + r];
    return KinematicsResult::success();
  }

  using ArmKinematicsInterface::computeInverseKinematics;
  KinematicsResult computeInverseKinematics(const Transform3D& pose, std::vector<double>& q,
                                            const std::vector<double>& seed) override {
    if (!pose.isFinite())
      return KinematicsResult::failure(KinematicsStatus::InvalidInput, "tool pose is not finite");
    // A seed is a hint: outside the limits it is clamped into them (as TRAC-IK does); only
    // its size and finiteness are errors.
    if (star::Status bad = star::checkJointValues(seed, jointCount(), "seed"); !bad)
      return KinematicsResult::failure(KinematicsStatus::InvalidInput, bad.message());
    analytic::Joints s = toJoints(seed.data());
    for (size_t j = 0; j < 6; ++j) s[j] = std::clamp(s[j], limits_.lower[j], limits_.upper[j]);
    KinematicsResult r = solveWithinLimits(pose, s);
    if (!r.ok()) return r;
    const analytic::Solution* best = nearest(s, nullptr);
    q.assign(best->q.begin(), best->q.end());
    return r;
  }

  using ArmKinematicsInterface::computeInverseKinematicsAll;
  KinematicsResult computeInverseKinematicsAll(const Transform3D& pose,
                                               JointSolutions& solutions) override {
    solutions.reset(6);
    if (!pose.isFinite())
      return KinematicsResult::failure(KinematicsStatus::InvalidInput, "tool pose is not finite");
    KinematicsResult r = solveWithinLimits(pose, analytic::Joints{});
    for (const analytic::Solution& c : candidates_)
      std::copy(c.q.begin(), c.q.end(), solutions.append());
    return r;
  }

  LinearTrajectoryResult computeLinearTrajectory(const Transform3D& start, const Transform3D& end,
                                                 manipulation_msgs::JointTrajectory& trajectory,
                                                 const std::vector<double>& last) override {
    return planner_->plan(start, end, trajectory, last);
  }

  // ChainSolver, for the LinePlanner: stays on the seed's branch, never switches silently.
  void fk(const double* q, Transform3D& pose) override {
    pose = analytic::forward(params_, toJoints(q));
  }

  KinematicsResult ik(const Transform3D& pose, const double* seed, double* q,
                      bool /*precise: closed form is exact*/) override {
    const analytic::Joints s = toJoints(seed);
    // A line seeds each waypoint with the previous answer, whose branch is known.
    const analytic::Branch branch =
        s == lastAnswer_.q ? lastAnswer_.branch : analytic::branchOf(params_, s);
    const analytic::ArmFilter arm{branch.shoulderBack, branch.elbowNegative,
                                  std::fabs(s[2]) < 1e-9};
    KinematicsResult r = solveWithinLimits(pose, s, &arm);
    const analytic::Solution* best = r.ok() ? nearest(s, &branch) : nullptr;
    if (!best) {
      r = solveWithinLimits(pose, s, nullptr);  // why: beyond reach, or only this branch fails
      std::ostringstream os;
      os << "the branch of the start (" << describe(branch) << ") "
         << (r.ok() ? "leaves the joint limits here" : r.message);
      return KinematicsResult::failure(KinematicsStatus::NoSolutionWithinLimits, os.str());
    }
    lastAnswer_ = *best;
    std::copy(best->q.begin(), best->q.end(), q);
    return KinematicsResult::success();
  }

  bool exact() const override { return true; }

 protected:
  Status configureHook() override {
    auto loaded = kinematics::loadChain(chainProps_, names_, limits_);
    if (!loaded) return loaded.status();
    auto params = analytic::parametersFromChain(loaded->chain);
    if (!params)
      return Status::Failure(
          kinematics::urdfWhere(findConfigFile(chainProps_.urdf()).value()) +
          "the chain is not of the P-Rob 3's closed-form kind: " + params.message());
    params_ = params.value();
    // A joint whose range reaches beyond [-pi, pi] has solutions 2 pi apart: room for each of
    // the eight with every copy, so that no call allocates.
    copiesPossible_ = false;
    size_t most = 8;
    for (size_t j = 0; j < 6; ++j) {
      copiesPossible_ = copiesPossible_ || limits_.lower[j] <= -M_PI || limits_.upper[j] >= M_PI;
      const double range = limits_.upper[j] - limits_.lower[j];
      most *= std::min<size_t>(3, static_cast<size_t>(range / (2 * M_PI)) + 1);
    }
    candidates_.clear();
    candidates_.reserve(most);
    planner_ = std::make_unique<planning::LinePlanner>(*this, limits_, names_);
    planner_->setSettings(lineProps_.settings());
    if (logger())
      logger()->info("closed form from {}: c1={} c2={} c3={} c4={} m", chainProps_.urdf(),
                     params_.c1, params_.c2, params_.c3, params_.c4);
    return Status::Ok();
  }

 private:
  static analytic::Joints toJoints(const double* q) {
    analytic::Joints j;
    std::copy_n(q, 6, j.begin());
    return j;
  }

  // All solutions within the limits, with their 2 pi copies where a joint's range allows,
  // into candidates_ (a fixed size: nothing allocated).
  KinematicsResult solveWithinLimits(const Transform3D& pose, const analytic::Joints& hint,
                                     const analytic::ArmFilter* only = nullptr) {
    candidates_.clear();
    if (analytic::inverse(params_, pose, hint, raw_, only) == analytic::SolveStatus::OutOfReach)
      return KinematicsResult::failure(KinematicsStatus::NoSolutionWithinLimits,
                                       "out of reach: the wrist centre is beyond the arm's reach");
    for (const analytic::Solution& s : raw_) {
      if (copiesPossible_)
        addCopies(s, 0, s.q);
      else if (withinLimits(s.q))
        addCandidate(s.q, s.branch);
    }
    if (candidates_.empty())
      return KinematicsResult::failure(KinematicsStatus::NoSolutionWithinLimits,
                                       "every solution of the pose is outside the joint limits");
    return KinematicsResult::success();
  }

  bool withinLimits(const analytic::Joints& q) const {
    for (size_t j = 0; j < 6; ++j)
      if (!limits_.contains(j, q[j])) return false;
    return true;
  }

  void addCandidate(const analytic::Joints& q, const analytic::Branch& branch) {
    for (const analytic::Solution& c : candidates_) {  // the singular cases can repeat one
      size_t same = 0;
      while (same < 6 && std::fabs(c.q[same] - q[same]) < 1e-12) ++same;
      if (same == 6) return;
    }
    candidates_.push_back({q, branch});
  }

  void addCopies(const analytic::Solution& s, size_t joint, analytic::Joints q) {
    if (joint == 6) {
      addCandidate(q, s.branch);
      return;
    }
    for (int k = -1; k <= 1; ++k) {
      const double v = s.q[joint] + 2 * M_PI * k;
      if (!limits_.contains(joint, v)) continue;
      q[joint] = v;
      addCopies(s, joint + 1, q);
    }
  }

  // The candidate nearest `seed` (on `branch`, if given; a joint within 1e-9 of zero counts as
  // either sign, since the branches meet there). A candidate's branch is the one it was built
  // on, which is branchOf() of it up to the signs of zero that the tolerance covers.
  const analytic::Solution* nearest(const analytic::Joints& seed, const analytic::Branch* branch) {
    const analytic::Solution* best = nullptr;
    double bestDistance = INFINITY;
    for (const analytic::Solution& c : candidates_) {
      if (branch) {
        const analytic::Branch& b = c.branch;
        const bool elbowOk = b.elbowNegative == branch->elbowNegative || std::fabs(c.q[2]) < 1e-9 ||
                             std::fabs(seed[2]) < 1e-9;
        const bool wristOk = b.wristNegative == branch->wristNegative || std::fabs(c.q[4]) < 1e-9 ||
                             std::fabs(seed[4]) < 1e-9;
        if (b.shoulderBack != branch->shoulderBack || !elbowOk || !wristOk) continue;
      }
      double d = 0;
      for (size_t j = 0; j < 6; ++j) d += (c.q[j] - seed[j]) * (c.q[j] - seed[j]);
      if (d < bestDistance) bestDistance = d, best = &c;
    }
    return best;
  }

  kinematics::ChainProperties chainProps_;
  planning::LineProperties lineProps_;
  analytic::Prob3Parameters params_;
  std::vector<std::string> names_;
  JointLimits limits_;
  bool copiesPossible_ = true;
  analytic::Solutions raw_;
  std::vector<analytic::Solution> candidates_;  // reserved for the most there can be
  analytic::Solution lastAnswer_;               // of ik(), with the branch it was built on
  std::unique_ptr<planning::LinePlanner> planner_;
};

}  // namespace star

STAR_EXPORT_PLUGIN(star::PluginArmPRob3AnalyticKinematics, star::ArmKinematicsInterface)
