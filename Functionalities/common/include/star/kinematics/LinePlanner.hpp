#pragma once
// The straight-line rules every kinematics plugin follows: sampling of KDL::Path_Line, each
// waypoint solved from the previous one, restarts with a perturbed first seed, continuity by
// joint-space midpoints (with subdivision), joint limits, and timing by a trapezoidal profile
// along the path, slowed until every joint is within its velocity and acceleration limits.
// A plugin supplies FK and IK through ChainSolver, in Transform3D and plain arrays: KDL's
// Path_Line stays inside the planner, and a plugin that is not built on KDL converts nothing.
#include <kdl/frames.hpp>
#include <kdl/path.hpp>

#include <memory>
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

KDL::Frame toKdl(const Transform3D& t);
Transform3D fromKdl(const KDL::Frame& f);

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
  // How far a pose is from the path's pose where it should be, in a form compared without a
  // root or an arctangent (one per midpoint adds up over a line): the squared distance, and the
  // angle between the orientations as r (sin, cos) of it, r about 1. The report takes metres()
  // and radians() of the worst ones only.
  struct Deviation {
    double pos2 = 0;          // m^2
    double sin = 0, cos = 1;  // sin >= 0: the angle is in [0, pi]
    inline double metres() const;
    inline double radians() const;
  };
  static inline Deviation offset(const Transform3D& on, const Transform3D& actual);
  // Whether a's angle is larger than b's.
  static inline bool turnsFurther(const Deviation& a, const Deviation& b);
  inline bool withinTolerance(const Deviation& d) const;
  inline void noteWorst(const Deviation& d);  // into the attempt's worst deviations
  // One attempt at the line; its buffers are kept from plan to plan.
  struct Attempt {
    std::unique_ptr<KDL::Path> path;
    Transform3D startPose;      // the path's at 0
    std::vector<double> start;  // lastJointState
    double length = 0;          // path parameter range
    size_t segments = 0;
    std::vector<double> points;    // flat, n per point
    std::vector<double> s;         // path parameter of each point
    Deviation worstPos, worstRot;  // of the points and midpoints appended
    double maxStep = 0;
    size_t failedWaypoint = 0;
    double completedFraction = 0;
    size_t count() const { return s.size(); }
  };
  KinematicsResult solveAttempt(int restart);
  // Appends qb (whose deviation from the path is devB) after qa if the step between them is
  // continuous, halving it up to `depth` times; pa and pb are the path's poses at sa and sb.
  bool appendContinuous(const double* qa, const Transform3D& pa, double sa, const double* qb,
                        const Transform3D& pb, double sb, Deviation devB, int depth,
                        KinematicsResult& failure);
  inline void append(const double* q, double s);
  const double* point(size_t i) const { return attempt_.points.data() + i * n_; }
  // Deviation of FK(q) from `on`, the path's pose where q should be.
  inline Deviation deviation(const double* q, const Transform3D& on);
  // The same for a point ik() solved for `target`: zero for an exact solver.
  inline Deviation solvedDeviation(const double* q, const Transform3D& target);
  inline Transform3D pathPose(double s) const;
  // The path's pose halfway between its poses a and b, a step of the given subdivision depth
  // apart, in closed form (the same pose as pathPose() there, up to rounding).
  inline Transform3D pathHalfway(const Transform3D& a, const Transform3D& b, int depth) const;
  // The path's pose one step (of the line's waypoints) after a, in closed form.
  inline Transform3D pathAfter(const Transform3D& a) const;
  // Every so many points the pose comes from Path_Line itself, so that rounding cannot add up.
  static constexpr size_t kPathAnchor = 16;
  KinematicsResult timeTrajectory(manipulation_msgs::JointTrajectory& out,
                                  LinearTrajectoryReport& report);

  ChainSolver& solver_;
  JointLimits limits_;
  std::vector<std::string> names_;
  LinePlannerSettings settings_;
  size_t n_;
  Attempt attempt_;
  // Per subdivision depth: a copy of qa, the joint-space midpoint and the solved path midpoint.
  std::vector<double> scratch_;
  // The path's turn over a step (level 0) and over its halvings (level l: 2^-l of a step),
  // and its shift over a step; see plan().
  std::vector<Transform3D::Matrix> turns_;
  Transform3D::Vector stepShift_{};
  bool exact_ = false;           // solver_.exact(), asked once per plan
  Deviation rotationTolerance_;  // settings_.rotationTolerance as a Deviation
  std::vector<double> seed_, q_, times_, velocity_;
  std::vector<double> perVelocity_, perAcceleration_;  // 1 / the limits the timing may use
};

}  // namespace star::kinematics
