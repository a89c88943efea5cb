#pragma once
// The straight-line rules every kinematics plugin follows: sampling of KDL::Path_Line, each
// waypoint solved from the previous one, restarts with a perturbed first seed, continuity by
// joint-space midpoints (with subdivision), joint limits, and timing by a trapezoidal profile
// along the path, slowed until every joint is within its velocity and acceleration limits.
// A plugin supplies FK and IK through ChainSolver, in Transform3D and plain arrays: KDL's
// Path_Line stays inside the planner (this header includes nothing of KDL), and a plugin that
// is not built on KDL converts nothing.
#include <memory>
#include <vector>

#include "star/ArmKinematicsInterface.hpp"

namespace star::planning {

struct LinePlannerSettings {
  double pathStep = 0.001;          // m between waypoints
  double rotationStep = 0.01;       // rad between waypoints
  double eqRadius = 0.2;            // m per rad, to measure rotation as path length
  double pathTolerance = 0.001;     // m, deviation of points and midpoints from the line
  double rotationTolerance = 0.01;  // rad
  int maxRestarts = 10;
  double restartPerturbation = 0.05;  // rad added per restart to the first seed
  int maxSubdivisions = 4;            // halvings of a step before it counts as discontinuous
  double maxToolSpeed = 0.25;         // m/s along the path (rotation via eqRadius)
  double maxToolAcceleration = 0.5;   // m/s^2
  // m/s^3 along the path: the path's time profile is the jerk-limited double S; 0: the trapezoid
  // (its acceleration steps at each corner).
  double maxToolJerk = 5.0;
  // Fraction of the joint velocity and acceleration limits a trajectory may use; the rest is
  // headroom for the arm's tracking (a trajectory at 100% cannot be followed with any lag).
  double limitMargin = 0.8;
};

// Joint arrays hold the arm's joint count of values (the limits' size); seed and q of ik() are
// never the same array.
class ChainSolver {
 public:
  virtual ~ChainSolver() = default;
  virtual void fk(const double* q, Transform3D& pose) = 0;
  // `precise` asks for the tight tolerance used at the goal.
  virtual KinematicsResult ik(const Transform3D& pose, const double* seed, double* q,
                              bool precise) = 0;
  // True when ik()'s answers give back the pose asked for up to rounding (a closed form, whose
  // tests prove it): the planner then takes a solved point as on the path and spends its FK on
  // the joint-space midpoints between points, which is where a line can leave the path.
  virtual bool exact() const { return false; }
};

// A longer line is refused as invalid input (1e6: 1 km at 1 mm, far beyond any reach).
inline constexpr double kMaxLineWaypoints = 1e6;

class LinePlanner {
 public:
  LinePlanner(ChainSolver& solver, const JointLimits& limits, std::vector<std::string> names);
  ~LinePlanner();
  LinePlanner(const LinePlanner&) = delete;
  LinePlanner& operator=(const LinePlanner&) = delete;

  void setSettings(const LinePlannerSettings& s);
  const LinePlannerSettings& settings() const;

  LinearTrajectoryResult plan(const Transform3D& start, const Transform3D& end,
                              manipulation_msgs::JointTrajectory& trajectory,
                              const std::vector<double>& lastJointState);

 private:
  class Impl;  // the line's KDL path and the buffers kept from plan to plan
  std::unique_ptr<Impl> impl_;
};

}  // namespace star::planning
