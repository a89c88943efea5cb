#pragma once
// Kinematics of a serial arm: forward and inverse kinematics and straight-line Cartesian
// trajectories. Units: m, rad; poses in the base frame. No KDL or Eigen types here.
// Implementations keep scratch buffers: one object serves one thread.
#include <algorithm>
#include <string>
#include <vector>

#include "star/Functionality.hpp"
#include "star/JointLimits.hpp"
#include "star/Status.hpp"
#include "star/Transform3D.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"

namespace star {

enum class KinematicsStatus {
  Success,
  InvalidInput,            // NaN/inf, wrong vector size, a start outside the limits, ...
  NoSolutionWithinLimits,  // the pose has no solution inside the joint limits
  DidNotConverge,          // the numerical solver ran out of iterations
  Discontinuity,           // consecutive waypoints are not joined by a continuous motion
  LimitsExceeded,          // no timing keeps every joint within its velocity/acceleration
  Collision,               // the motion would collide (the caller's collision check says so)
};
const char* toString(KinematicsStatus s);

// A failure the planner and the driver tell apart by its code (Status.hpp: the convention).
using KinematicsResult = Result<KinematicsStatus>;

// What a straight-line computation did, also when it failed.
struct LinearTrajectoryReport {
  size_t waypoints = 0;           // samples of the line, the start included
  size_t failedWaypoint = 0;      // 1-based index of the first waypoint that failed (0: none)
  double completedFraction = 0;   // of the path length, reached by the last attempt
  int restarts = 0;               // attempts after the first
  double timeScale = 1;           // tool speed and acceleration were scaled by this (<= 1)
  double maxPathDeviation_m = 0;  // of points and joint-space midpoints from the line
  double maxRotationDeviation_rad = 0;
  double maxJointStep_rad = 0;
  double duration_s = 0;
};

struct LinearTrajectoryResult : KinematicsResult {
  LinearTrajectoryReport report;
};

// The joint solutions of one pose, stored flat in a buffer the caller owns: reused from call to
// call, it allocates only until it has held the most solutions asked for.
class JointSolutions {
 public:
  // One solution: jointCount() values, valid until the buffer is next written.
  struct View {
    const double* values;
    size_t count;
    const double* begin() const { return values; }
    const double* end() const { return values + count; }
    double operator[](size_t j) const { return values[j]; }
    std::vector<double> toVector() const { return {begin(), end()}; }
  };

  size_t size() const { return solutions_; }
  bool empty() const { return solutions_ == 0; }
  size_t jointCount() const { return joints_; }
  View operator[](size_t i) const { return {values_.data() + i * joints_, joints_}; }

  // For implementations: empties the buffer for solutions of `jointCount` values each, keeping
  // its memory; append() gives the next solution's values to fill.
  void reset(size_t jointCount) {
    joints_ = jointCount;
    solutions_ = 0;
  }
  double* append() {
    const size_t end = (solutions_ + 1) * joints_;
    if (values_.size() < end) values_.resize(end);
    return values_.data() + (solutions_++) * joints_;
  }
  void reserve(size_t solutions) {
    if (values_.size() < solutions * joints_) values_.resize(solutions * joints_);
  }

 private:
  size_t joints_ = 0, solutions_ = 0;
  std::vector<double> values_;
};

// The tool centre point's geometric Jacobian at one configuration: column j is the tool's twist
// per rad/s of joint j, rows vx vy vz (m/s, the velocity of the tool centre point) and wx wy wz
// (rad/s), both in the base frame. Stored column-major in a buffer the caller owns, which
// allocates only when it grows (the jog controller asks for one every driver period).
class ToolJacobian {
 public:
  static constexpr size_t kRows = 6;
  // For implementations: 6 x `joints`, every value 0.
  void reset(size_t joints) {
    joints_ = joints;
    values_.assign(kRows * joints, 0.0);
  }
  size_t joints() const { return joints_; }
  double operator()(size_t row, size_t joint) const { return values_[joint * kRows + row]; }
  double& operator()(size_t row, size_t joint) { return values_[joint * kRows + row]; }
  const double* column(size_t joint) const { return values_.data() + joint * kRows; }

 private:
  size_t joints_ = 0;
  std::vector<double> values_;
};

class ArmKinematicsInterface : public Functionality {
 public:
  static constexpr const char* kInterfaceName = "star::ArmKinematicsInterface";

  virtual const std::vector<std::string>& jointNames() const = 0;
  virtual const JointLimits& limits() const = 0;
  size_t jointCount() const { return jointNames().size(); }
  // The fraction of the velocity and acceleration limits a planned motion may use, the rest
  // being headroom for tracking: the plugin's lines and the driver's joint motions alike, so
  // that one property sets it.
  virtual double limitMargin() const = 0;

  virtual KinematicsResult computeDirectKinematics(const std::vector<double>& jointState,
                                                   Transform3D& toolPose) = 0;
  // jointInit is a hint: outside the joint limits it is clamped into them (as TRAC-IK does);
  // only a wrong size or a non-finite value is refused. jointState may be jointInit itself.
  virtual KinematicsResult computeInverseKinematics(const Transform3D& toolPose,
                                                    std::vector<double>& jointState,
                                                    const std::vector<double>& jointInit) = 0;
  // Seeded with all zeros: the arm upright. Without allocating once jointState has its size.
  KinematicsResult computeInverseKinematics(const Transform3D& toolPose,
                                            std::vector<double>& jointState) {
    jointState.assign(jointCount(), 0.0);
    return computeInverseKinematics(toolPose, jointState, jointState);
  }
  // Every solution within the joint limits into `solutions` (emptied first), for plugins that
  // can enumerate them; the default gives the single answer from the zero seed.
  virtual KinematicsResult computeInverseKinematicsAll(const Transform3D& toolPose,
                                                       JointSolutions& solutions) {
    std::vector<double> q;
    KinematicsResult r = computeInverseKinematics(toolPose, q);
    solutions.reset(jointCount());
    if (r.ok()) std::copy(q.begin(), q.end(), solutions.append());
    return r;
  }
  // The same as vectors, for tools and tests (allocates on every call).
  KinematicsResult computeInverseKinematicsAll(const Transform3D& toolPose,
                                               std::vector<std::vector<double>>& solutions) {
    JointSolutions all;
    KinematicsResult r = computeInverseKinematicsAll(toolPose, all);
    solutions.clear();
    for (size_t i = 0; i < all.size(); ++i) solutions.push_back(all[i].toVector());
    return r;
  }
  // The tool's Jacobian at `jointState` (ToolJacobian says what it holds). A plugin that knows
  // its chain overrides this with the exact one, without allocating once `jacobian` has its
  // size; the default differentiates computeDirectKinematics numerically (central differences,
  // error about 1e-9) and allocates, for plugins written before there was a Jacobian.
  virtual KinematicsResult computeJacobian(const std::vector<double>& jointState,
                                           ToolJacobian& jacobian);
  // A straight line from start to end, every waypoint solved, timed within the limits. The
  // first point is lastJointState (the arm is there; start must be its pose).
  virtual LinearTrajectoryResult computeLinearTrajectory(
      const Transform3D& start, const Transform3D& end,
      manipulation_msgs::JointTrajectory& trajectory,
      const std::vector<double>& lastJointState) = 0;
};

}  // namespace star
