#pragma once
// The straight-line rules every kinematics plugin follows: sampling of KDL::Path_Line, each
// waypoint solved from the previous one, restarts with a perturbed first seed, continuity by
// joint-space midpoints (with subdivision), joint limits, and timing by a trapezoidal profile
// along the path, slowed until every joint is within its velocity and acceleration limits.
// A plugin supplies FK and IK through ChainSolver.
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/path.hpp>

#include <vector>

#include "star/ArmKinematicsInterface.hpp"

namespace star::kinematics {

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
  // Fraction of the joint velocity and acceleration limits a trajectory may use; the rest is
  // headroom for the arm's tracking (a trajectory at 100% cannot be followed with any lag).
  double limitMargin = 0.8;
};

class ChainSolver {
 public:
  virtual ~ChainSolver() = default;
  virtual void fk(const KDL::JntArray& q, KDL::Frame& pose) = 0;
  // `precise` asks for the tight tolerance used at the goal.
  virtual KinematicsResult ik(const KDL::Frame& pose, const KDL::JntArray& seed, KDL::JntArray& q,
                              bool precise) = 0;
};

KDL::Frame toKdl(const Transform3D& t);
Transform3D fromKdl(const KDL::Frame& f);

// Empty when q has the right size, is finite and within limits (tolerance `slack`).
std::string checkJoints(const std::vector<double>& q, const JointLimits& limits, const char* what,
                        double slack = 1e-9);

// A longer line is refused as invalid input (1e6: 1 km at 1 mm, far beyond any reach).
inline constexpr double kMaxLineWaypoints = 1e6;

class LinePlanner {
 public:
  LinePlanner(ChainSolver& solver, const JointLimits& limits, std::vector<std::string> names);
  void setSettings(const LinePlannerSettings& s) { settings_ = s; }
  const LinePlannerSettings& settings() const { return settings_; }

  LinearTrajectoryResult plan(const Transform3D& start, const Transform3D& end,
                              manipulation_msgs::JointTrajectory& trajectory,
                              const std::vector<double>& lastJointState);

 private:
  struct Attempt;
  KinematicsResult solveAttempt(Attempt& a, int restart);
  struct Deviation {
    double pos = 0, rot = 0;  // m, rad from the path
  };
  // Appends qb (whose deviation from the path is devB) after qa if the step between them is
  // continuous, halving it up to `depth` times.
  bool appendContinuous(Attempt& a, KDL::JntArray qa, double sa, const KDL::JntArray& qb, double sb,
                        Deviation devB, int depth, KinematicsResult& failure);
  // Deviation of FK(q) from the path at s.
  Deviation deviation(const KDL::JntArray& q, double s);
  KinematicsResult timeTrajectory(Attempt& a, manipulation_msgs::JointTrajectory& out,
                                  LinearTrajectoryReport& report);

  ChainSolver& solver_;
  JointLimits limits_;
  std::vector<std::string> names_;
  LinePlannerSettings settings_;
  size_t n_;
  const KDL::Path* pathPose_ = nullptr;  // the line being planned
};

}  // namespace star::kinematics
