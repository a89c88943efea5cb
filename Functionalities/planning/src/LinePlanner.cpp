#include "star/planning/LinePlanner.hpp"

#include <kdl/path_line.hpp>
#include <kdl/rotational_interpolation_sa.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "star/kdl_chain/KdlFrames.hpp"
#include "star/trajectory/PathTiming.hpp"

namespace star::planning {

using kinematics::fromKdl;
using kinematics::toKdl;

class LinePlanner::Impl {
 public:
  Impl(ChainSolver& solver, const JointLimits& limits, std::vector<std::string> names);
  LinearTrajectoryResult plan(const Transform3D& start, const Transform3D& end,
                              manipulation_msgs::JointTrajectory& trajectory,
                              const std::vector<double>& lastJointState);
  LinePlannerSettings settings_;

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
  // The line must start where the arm is: both poses finite, lastJointState within the limits
  // and its pose (into `here`) at `start`.
  KinematicsResult checkStart(const Transform3D& start, const Transform3D& end,
                              const std::vector<double>& lastJointState, Transform3D& here);
  // The path from `here` to `end`, its waypoints and the buffers and steps that solving and
  // subdividing it use; refused if the line would need too many waypoints.
  KinematicsResult preparePath(const Transform3D& here, const Transform3D& end, double linear,
                               double angular);
  // Attempts until one succeeds or the restarts run out; the last one's numbers into `report`.
  KinematicsResult solveWithRestarts(LinearTrajectoryReport& report);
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
  // The points timed (trajectory::PathTiming: the path profile of the tool's limits, a spline
  // through the points, stretched until every joint is within its limits) into `out`.
  KinematicsResult timeTrajectory(manipulation_msgs::JointTrajectory& out,
                                  LinearTrajectoryReport& report);
  KinematicsResult timingFailure();

  ChainSolver& solver_;
  JointLimits limits_;
  std::vector<std::string> names_;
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
  std::vector<double> seed_, q_;
  trajectory::PathTiming timing_;  // its buffers kept from plan to plan
};

LinePlanner::Impl::Impl(ChainSolver& solver, const JointLimits& limits,
                        std::vector<std::string> names)
    : solver_(solver), limits_(limits), names_(std::move(names)), n_(limits.lower.size()) {}

LinePlanner::LinePlanner(ChainSolver& solver, const JointLimits& limits,
                         std::vector<std::string> names)
    : impl_(std::make_unique<Impl>(solver, limits, std::move(names))) {}
LinePlanner::~LinePlanner() = default;
void LinePlanner::setSettings(const LinePlannerSettings& s) { impl_->settings_ = s; }
const LinePlannerSettings& LinePlanner::settings() const { return impl_->settings_; }
LinearTrajectoryResult LinePlanner::plan(const Transform3D& start, const Transform3D& end,
                                         manipulation_msgs::JointTrajectory& trajectory,
                                         const std::vector<double>& lastJointState) {
  return impl_->plan(start, end, trajectory, lastJointState);
}

// The private helpers below run per point or per midpoint: `inline` lets the compiler inline
// them, which it does not do for a shared library's other functions (they could be interposed).
inline Transform3D LinePlanner::Impl::pathPose(double s) const {
  return fromKdl(attempt_.path->Pos(s));
}

namespace {
// The pose a with its rotation turned on by `turn` (in a's frame), at `position`.
inline Transform3D turnedOn(const Transform3D& a, const Transform3D::Matrix& turn,
                            const Transform3D::Vector& position) {
  const auto& ra = a.rotation();
  Transform3D::Matrix r;
  for (size_t i = 0; i < 3; ++i)
    for (size_t j = 0; j < 3; ++j)
      r[3 * i + j] =
          ra[3 * i] * turn[j] + ra[3 * i + 1] * turn[3 + j] + ra[3 * i + 2] * turn[6 + j];
  return Transform3D(position, r);
}
}  // namespace

inline Transform3D LinePlanner::Impl::pathHalfway(const Transform3D& a, const Transform3D& b,
                                                  int depth) const {
  const auto& pa = a.position();
  const auto& pb = b.position();
  return turnedOn(a, turns_[static_cast<size_t>(settings_.maxSubdivisions - depth + 1)],
                  {0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1]), 0.5 * (pa[2] + pb[2])});
}

inline Transform3D LinePlanner::Impl::pathAfter(const Transform3D& a) const {
  const auto& p = a.position();
  return turnedOn(a, turns_[0], {p[0] + stepShift_[0], p[1] + stepShift_[1], p[2] + stepShift_[2]});
}

inline double LinePlanner::Impl::Deviation::metres() const { return std::sqrt(pos2); }
inline double LinePlanner::Impl::Deviation::radians() const { return std::atan2(sin, cos); }

inline LinePlanner::Impl::Deviation LinePlanner::Impl::offset(const Transform3D& on,
                                                              const Transform3D& actual) {
  const auto& pa = on.position();
  const auto& pb = actual.position();
  Deviation d;
  for (size_t i = 0; i < 3; ++i) d.pos2 += (pb[i] - pa[i]) * (pb[i] - pa[i]);
  // The angle of Ra^T Rb from its trace and its skew part, as rotationDistance() takes it.
  const auto& ra = on.rotation();
  const auto& rb = actual.rotation();
  auto r = [&](size_t i, size_t j) {
    return ra[i] * rb[j] + ra[3 + i] * rb[3 + j] + ra[6 + i] * rb[6 + j];
  };
  const double x = r(2, 1) - r(1, 2), y = r(0, 2) - r(2, 0), z = r(1, 0) - r(0, 1);
  d.sin = 0.5 * std::sqrt(x * x + y * y + z * z);
  d.cos = 0.5 * (r(0, 0) + r(1, 1) + r(2, 2) - 1);
  return d;
}

inline bool LinePlanner::Impl::turnsFurther(const Deviation& a, const Deviation& b) {
  // sin(angle a - angle b) > 0, both angles in [0, pi].
  return a.sin * b.cos - a.cos * b.sin > 0;
}

inline bool LinePlanner::Impl::withinTolerance(const Deviation& d) const {
  const double tol = settings_.pathTolerance;
  // guard: line-deviation
  // loosened: d.pos2 > tol * tol => d.pos2 > 4 * tol * tol
  if (d.pos2 > tol * tol) return false;
  // guard: line-rotation-deviation
  if (settings_.rotationTolerance < M_PI && turnsFurther(d, rotationTolerance_)) return false;
  return true;
}

inline void LinePlanner::Impl::noteWorst(const Deviation& d) {
  if (d.pos2 > attempt_.worstPos.pos2) attempt_.worstPos = d;
  if (turnsFurther(d, attempt_.worstRot)) attempt_.worstRot = d;
}

inline LinePlanner::Impl::Deviation LinePlanner::Impl::deviation(const double* q,
                                                                 const Transform3D& on) {
  Transform3D actual;
  solver_.fk(q, actual);
  return offset(on, actual);
}

inline LinePlanner::Impl::Deviation LinePlanner::Impl::solvedDeviation(const double* q,
                                                                       const Transform3D& target) {
  return exact_ ? Deviation{} : deviation(q, target);
}

inline void LinePlanner::Impl::append(const double* q, double s) {
  // Value by value: a range insert of six doubles is a call to memmove.
  for (size_t j = 0; j < n_; ++j) attempt_.points.push_back(q[j]);
  attempt_.s.push_back(s);
}

LinearTrajectoryResult LinePlanner::Impl::plan(const Transform3D& start, const Transform3D& end,
                                               manipulation_msgs::JointTrajectory& trajectory,
                                               const std::vector<double>& lastJointState) {
  LinearTrajectoryResult result;
  auto fail = [&](KinematicsStatus st, std::string why) {
    result.code = st;
    result.message = std::move(why);
    trajectory.points.clear();
    return result;
  };
  Transform3D here;
  if (KinematicsResult bad = checkStart(start, end, lastJointState, here); !bad.ok())
    return fail(bad.code, std::move(bad.message));
  const double linear = positionDistance(here, end);
  const double angular = rotationDistance(here, end);
  trajectory.joint_names = names_;
  if (linear < 1e-9 && angular < 1e-9) {  // already there: the arm stays
    trajectory.points.clear();
    trajectory.points.push_back({lastJointState, std::vector<double>(n_, 0.0), 0.0});
    result.report.waypoints = 1;
    result.report.completedFraction = 1;
    return result;
  }
  if (KinematicsResult bad = preparePath(here, end, linear, angular); !bad.ok())
    return fail(bad.code, std::move(bad.message));
  result.report.waypoints = attempt_.segments + 1;
  KinematicsResult last = solveWithRestarts(result.report);
  if (!last.ok()) {
    std::ostringstream os;
    os << last.message << "; " << result.report.restarts << " restarts";
    return fail(last.code, os.str());
  }
  KinematicsResult timed = timeTrajectory(trajectory, result.report);
  if (!timed.ok()) return fail(timed.code, timed.message);
  return result;
}

KinematicsResult LinePlanner::Impl::checkStart(const Transform3D& start, const Transform3D& end,
                                               const std::vector<double>& lastJointState,
                                               Transform3D& here) {
  if (!start.isFinite())
    return KinematicsResult::failure(KinematicsStatus::InvalidInput, "start pose is not finite");
  if (!end.isFinite())
    return KinematicsResult::failure(KinematicsStatus::InvalidInput, "goal pose is not finite");
  // guard: line-start-limits
  // loosened: 1e-9 => 0.01
  if (Status bad = checkJointLimits(limits_, lastJointState, "lastJointState", 1e-9); !bad)
    return KinematicsResult::failure(KinematicsStatus::InvalidInput, bad.message());
  attempt_.start = lastJointState;
  solver_.fk(attempt_.start.data(), here);
  const double startOff = positionDistance(here, start);
  const double startRot = rotationDistance(here, start);
  // guard: line-start-pose
  // loosened: startOff > settings_.pathTolerance => startOff > 2 * settings_.pathTolerance
  // loosened: startRot > settings_.rotationTolerance => startRot > 2 * settings_.rotationTolerance
  if (startOff > settings_.pathTolerance || startRot > settings_.rotationTolerance) {
    std::ostringstream os;
    os << "start pose is " << startOff * 1000 << " mm and " << startRot
       << " rad away from the pose of lastJointState; the line must start where the arm is";
    return KinematicsResult::failure(KinematicsStatus::InvalidInput, os.str());
  }
  return KinematicsResult::success();
}

KinematicsResult LinePlanner::Impl::preparePath(const Transform3D& here, const Transform3D& end,
                                                double linear, double angular) {
  Attempt& a = attempt_;
  // Path_Line owns the interpolator it is given (aggregate = true).
  a.path = std::make_unique<KDL::Path_Line>(toKdl(here), toKdl(end),
                                            new KDL::RotationalInterpolation_SingleAxis(),
                                            settings_.eqRadius, true);
  a.length = a.path->PathLength();
  // A finite but absurd goal (1e297 m away, found by fuzzing) must not reach the size_t cast,
  // which is undefined for such a value; no arm's line needs a million waypoints.
  const double segments = std::max({1.0, std::ceil(linear / settings_.pathStep - 1e-9),
                                    std::ceil(angular / settings_.rotationStep - 1e-9)});
  if (!(segments <= kMaxLineWaypoints)) {
    std::ostringstream os;
    os << "the goal is " << linear << " m and " << angular
       << " rad from the start: that would be more than " << kMaxLineWaypoints
       << " waypoints at PathStep and RotationStep; no arm reaches that far";
    return KinematicsResult::failure(KinematicsStatus::InvalidInput, os.str());
  }
  a.segments = static_cast<size_t>(segments);
  a.points.reserve((a.segments + 1) * n_);
  a.s.reserve(a.segments + 1);
  seed_.resize(n_);
  q_.resize(n_);
  scratch_.resize(static_cast<size_t>(settings_.maxSubdivisions + 1) * 3 * n_);
  // The path's turn over a step and over each halving of it, in the moving frame: the
  // single-axis interpolation is R(s) = R(0) Rot(axis, c s), and turns about one axis add up,
  // so R(s + h) = R(s) R(0)^T R(h) for every s; the position moves by the same shift per step.
  a.startPose = pathPose(0);
  const double step = a.length / static_cast<double>(a.segments);
  turns_.resize(static_cast<size_t>(settings_.maxSubdivisions + 2));
  for (size_t level = 0; level < turns_.size(); ++level)
    turns_[level] = (a.startPose.inverse() * pathPose(std::ldexp(step, -int(level)))).rotation();
  const Transform3D first = pathPose(step);
  for (size_t i = 0; i < 3; ++i) stepShift_[i] = first.position()[i] - a.startPose.position()[i];
  exact_ = solver_.exact();
  rotationTolerance_ = {0, std::sin(settings_.rotationTolerance),
                        std::cos(settings_.rotationTolerance)};
  return KinematicsResult::success();
}

KinematicsResult LinePlanner::Impl::solveWithRestarts(LinearTrajectoryReport& report) {
  const Attempt& a = attempt_;
  KinematicsResult last;
  for (int restart = 0; restart <= settings_.maxRestarts; ++restart) {
    last = solveAttempt(restart);
    report.restarts = restart;
    if (last.ok()) break;
  }
  report.failedWaypoint = last.ok() ? 0 : a.failedWaypoint;
  report.completedFraction = last.ok() ? 1.0 : a.completedFraction;
  report.maxPathDeviation_m = a.worstPos.metres();
  report.maxRotationDeviation_rad = a.worstRot.radians();
  report.maxJointStep_rad = a.maxStep;
  return last;
}

KinematicsResult LinePlanner::Impl::solveAttempt(int restart) {
  Attempt& a = attempt_;
  a.points.clear();
  a.s.clear();
  append(a.start.data(), 0.0);
  a.worstPos = a.worstRot = Deviation{};
  a.maxStep = 0;
  a.failedWaypoint = 0;
  a.completedFraction = 0;

  // Only the seed of waypoint 1 is perturbed: point 0 is where the arm is. Alternate signs
  // per joint, growing with each restart, kept inside the limits.
  for (size_t j = 0; j < n_; ++j) {
    const double sign = (j % 2 == 0) ? 1.0 : -1.0;
    seed_[j] = std::clamp(a.start[j] + sign * restart * settings_.restartPerturbation,
                          limits_.lower[j], limits_.upper[j]);
  }
  Transform3D from = a.startPose;  // the path's pose at the last point appended
  for (size_t i = 1; i <= a.segments; ++i) {
    const double si = a.length * static_cast<double>(i) / static_cast<double>(a.segments);
    const bool goal = i == a.segments;
    // Path_Line itself at every kPathAnchor-th point and at the goal, the points between by
    // one step on from the previous (the same pose up to rounding, without a sine and cosine).
    const Transform3D target = goal || i % kPathAnchor == 0 ? pathPose(si) : pathAfter(from);
    KinematicsResult r =
        solver_.ik(target, i == 1 ? seed_.data() : point(a.count() - 1), q_.data(), goal);
    if (!r.ok()) {
      a.failedWaypoint = i + 1;  // 1-based, the start being waypoint 1
      a.completedFraction = a.s.back() / a.length;
      std::ostringstream os;
      os << "waypoint " << i + 1 << " of " << a.segments + 1 << " (at " << 100.0 * si / a.length
         << "% of the line): " << r.message;
      return KinematicsResult::failure(r.code, os.str());
    }
    KinematicsResult gap;
    if (!appendContinuous(point(a.count() - 1), from, a.s.back(), q_.data(), target, si,
                          solvedDeviation(q_.data(), target), settings_.maxSubdivisions, gap)) {
      a.failedWaypoint = i + 1;
      a.completedFraction = a.s.back() / a.length;
      std::ostringstream os;
      os << "discontinuity between waypoints " << i << " and " << i + 1 << " of " << a.segments + 1
         << ": " << gap.message;
      return KinematicsResult::failure(gap.code, os.str());
    }
    from = target;
  }
  return KinematicsResult::success();
}

bool LinePlanner::Impl::appendContinuous(const double* qaIn, const Transform3D& pa, double sa,
                                         const double* qb, const Transform3D& pb, double sb,
                                         Deviation devB, int depth, KinematicsResult& failure) {
  double* qa = scratch_.data() + static_cast<size_t>(depth) * 3 * n_;
  double* mid = qa + n_;
  double* qm = mid + n_;
  double step = 0;
  for (size_t j = 0; j < n_; ++j) {
    mid[j] = 0.5 * (qaIn[j] + qb[j]);
    step = std::max(step, std::fabs(qb[j] - qaIn[j]));
  }
  const double sm = 0.5 * (sa + sb);
  const Deviation devMid = deviation(mid, pathHalfway(pa, pb, depth));
  Attempt& a = attempt_;
  if (withinTolerance(devMid) && withinTolerance(devB)) {
    noteWorst(devMid);
    noteWorst(devB);
    a.maxStep = std::max(a.maxStep, step);
    append(qb, sb);
    return true;
  }
  if (depth <= 0) {
    std::ostringstream os;
    os << "the joint-space midpoint is " << devMid.metres() * 1000 << " mm and " << devMid.radians()
       << " rad off the line (joint step up to " << step << " rad)";
    failure = KinematicsResult::failure(KinematicsStatus::Discontinuity, os.str());
    return false;
  }
  // Subdivide: solve the path's midpoint from qa and check both halves. A point the trajectory
  // keeps is solved for the path's own pose there. qaIn may be a point of the attempt, which
  // an append moves: this depth's own copy of it.
  std::copy(qaIn, qaIn + n_, qa);
  const Transform3D onPath = pathPose(sm);
  KinematicsResult r = solver_.ik(onPath, qa, qm, false);
  if (!r.ok()) {
    failure = KinematicsResult::failure(KinematicsStatus::Discontinuity,
                                        "subdividing the step failed: " + r.message);
    return false;
  }
  // qb's deviation is known; only the new point's is computed. The deeper depths' scratch lies
  // below this one's, so qm stays put while they work.
  return appendContinuous(qa, pa, sa, qm, onPath, sm, solvedDeviation(qm, onPath), depth - 1,
                          failure) &&
         appendContinuous(point(a.count() - 1), onPath, sm, qb, pb, sb, devB, depth - 1, failure);
}

// Which joint and waypoint keep the last pass's times from any timing within the limits.
KinematicsResult LinePlanner::Impl::timingFailure() {
  const trajectory::PathTiming::Worst at = timing_.worst();
  std::ostringstream os;
  os << "no timing keeps joint " << at.joint + 1 << " within its " << at.limit
     << " limit near waypoint " << at.where + 1 << " (the line passes too close to a singularity)";
  return KinematicsResult::failure(KinematicsStatus::LimitsExceeded, os.str());
}

KinematicsResult LinePlanner::Impl::timeTrajectory(manipulation_msgs::JointTrajectory& out,
                                                   LinearTrajectoryReport& report) {
  // The waypoints are evenly spaced along the path, so near its ends, where the profile is slow,
  // they are far apart in time: points are added there, this far apart at full scale.
  constexpr double kMaxPointSpacing = 0.01;  // s
  // The attempt's points go to the timing and come back, so that both keep their buffers.
  std::swap(timing_.points(), attempt_.points);
  std::swap(timing_.s(), attempt_.s);
  timing_.setJointLimits(limits_, settings_.limitMargin);
  // Jerk-limited when MaxToolJerk is > 0, else the trapezoid.
  timing_.setPathLimits({settings_.maxToolSpeed, settings_.maxToolAcceleration,
                         settings_.maxToolJerk > 0 ? settings_.maxToolJerk
                                                   : std::numeric_limits<double>::infinity()});
  timing_.refineSlowSegments(kMaxPointSpacing);
  KinematicsResult result = KinematicsResult::success();
  if (timing_.time(0.999)) {
    report.timeScale = timing_.scale();
    report.duration_s = timing_.duration();
    out.joint_names = names_;
    timing_.write(out);
  } else {
    result = timingFailure();
  }
  std::swap(timing_.points(), attempt_.points);
  std::swap(timing_.s(), attempt_.s);
  return result;
}

}  // namespace star::planning
