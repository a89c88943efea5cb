#pragma once
// Kinematics of a serial arm: forward and inverse kinematics and straight-line Cartesian
// trajectories. Units: m, rad; poses in the base frame. No KDL or Eigen types here.
// Implementations keep scratch buffers: one object serves one thread.
#include <string>
#include <vector>

#include "star/Functionality.hpp"
#include "star/JointLimits.hpp"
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

struct KinematicsResult {
  KinematicsStatus status = KinematicsStatus::Success;
  std::string message;  // what and where, for the user
  bool ok() const { return status == KinematicsStatus::Success; }

  static KinematicsResult success() { return {}; }
  static KinematicsResult failure(KinematicsStatus s, std::string why) {
    return {s, std::move(why)};
  }
};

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

class ArmKinematicsInterface : public Functionality {
 public:
  static constexpr const char* kInterfaceName = "star::ArmKinematicsInterface";

  virtual const std::vector<std::string>& jointNames() const = 0;
  virtual const JointLimits& limits() const = 0;
  size_t jointCount() const { return jointNames().size(); }

  virtual KinematicsResult computeDirectKinematics(const std::vector<double>& jointState,
                                                   Transform3D& toolPose) = 0;
  // Seeded with all zeros: the arm upright.
  virtual KinematicsResult computeInverseKinematics(const Transform3D& toolPose,
                                                    std::vector<double>& jointState) = 0;
  // jointInit is a hint: outside the joint limits it is clamped into them (as TRAC-IK does);
  // only a wrong size or a non-finite value is refused.
  virtual KinematicsResult computeInverseKinematics(const Transform3D& toolPose,
                                                    std::vector<double>& jointState,
                                                    const std::vector<double>& jointInit) = 0;
  // Every solution within the joint limits, for plugins that can enumerate them; the default
  // gives the single answer from the zero seed.
  virtual KinematicsResult computeInverseKinematicsAll(
      const Transform3D& toolPose, std::vector<std::vector<double>>& solutions) {
    std::vector<double> q;
    KinematicsResult r = computeInverseKinematics(toolPose, q);
    solutions.clear();
    if (r.ok()) solutions.push_back(q);
    return r;
  }
  // A straight line from start to end, every waypoint solved, timed within the limits. The
  // first point is lastJointState (the arm is there; start must be its pose).
  virtual LinearTrajectoryResult computeLinearTrajectory(
      const Transform3D& start, const Transform3D& end,
      manipulation_msgs::JointTrajectory& trajectory,
      const std::vector<double>& lastJointState) = 0;
};

}  // namespace star
