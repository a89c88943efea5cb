#include "star/kinematics/LinePlanner.hpp"

#include <kdl/path_line.hpp>
#include <kdl/rotational_interpolation_sa.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "star/TrapezoidProfile.hpp"

namespace star::kinematics {

KDL::Frame toKdl(const Transform3D& t) {
  const auto& r = t.rotation();
  const auto& p = t.position();
  return KDL::Frame(KDL::Rotation(r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8]),
                    KDL::Vector(p[0], p[1], p[2]));
}

Transform3D fromKdl(const KDL::Frame& f) {
  const KDL::Rotation& m = f.M;
  return Transform3D({f.p.x(), f.p.y(), f.p.z()}, {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1),
                                                   m(1, 2), m(2, 0), m(2, 1), m(2, 2)});
}

LinePlanner::LinePlanner(ChainSolver& solver, const JointLimits& limits,
                         std::vector<std::string> names)
    : solver_(solver), limits_(limits), names_(std::move(names)), n_(limits.lower.size()) {}

Transform3D LinePlanner::pathPose(double s) const { return fromKdl(attempt_.path->Pos(s)); }

LinePlanner::Deviation LinePlanner::deviation(const double* q, const Transform3D& on) {
  Transform3D actual;
  solver_.fk(q, actual);
  return {positionDistance(on, actual), rotationDistance(on, actual)};
}

LinePlanner::Deviation LinePlanner::solvedDeviation(const double* q, const Transform3D& target) {
  return solver_.exact() ? Deviation{} : deviation(q, target);
}

void LinePlanner::append(const double* q, double s) {
  attempt_.points.insert(attempt_.points.end(), q, q + n_);
  attempt_.s.push_back(s);
}

LinearTrajectoryResult LinePlanner::plan(const Transform3D& start, const Transform3D& end,
                                         manipulation_msgs::JointTrajectory& trajectory,
                                         const std::vector<double>& lastJointState) {
  LinearTrajectoryResult result;
  auto fail = [&](KinematicsStatus st, std::string why) {
    result.code = st;
    result.message = std::move(why);
    trajectory.points.clear();
    return result;
  };
  if (!start.isFinite()) return fail(KinematicsStatus::InvalidInput, "start pose is not finite");
  if (!end.isFinite()) return fail(KinematicsStatus::InvalidInput, "goal pose is not finite");
  if (Status bad = checkJointLimits(limits_, lastJointState, "lastJointState", 1e-9); !bad)
    return fail(KinematicsStatus::InvalidInput, bad.message());

  Attempt& a = attempt_;
  a.start = lastJointState;
  Transform3D here;
  solver_.fk(a.start.data(), here);
  const double startOff = positionDistance(here, start);
  const double startRot = rotationDistance(here, start);
  if (startOff > settings_.pathTolerance || startRot > settings_.rotationTolerance) {
    std::ostringstream os;
    os << "start pose is " << startOff * 1000 << " mm and " << startRot
       << " rad away from the pose of lastJointState; the line must start where the arm is";
    return fail(KinematicsStatus::InvalidInput, os.str());
  }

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
    return fail(KinematicsStatus::InvalidInput, os.str());
  }
  a.segments = static_cast<size_t>(segments);
  result.report.waypoints = a.segments + 1;
  a.points.reserve((a.segments + 1) * n_);
  a.s.reserve(a.segments + 1);
  seed_.resize(n_);
  q_.resize(n_);
  scratch_.resize(static_cast<size_t>(settings_.maxSubdivisions + 1) * 3 * n_);

  KinematicsResult last;
  for (int restart = 0; restart <= settings_.maxRestarts; ++restart) {
    last = solveAttempt(restart);
    result.report.restarts = restart;
    if (last.ok()) break;
  }
  result.report.failedWaypoint = last.ok() ? 0 : a.failedWaypoint;
  result.report.completedFraction = last.ok() ? 1.0 : a.completedFraction;
  result.report.maxPathDeviation_m = a.maxPos;
  result.report.maxRotationDeviation_rad = a.maxRot;
  result.report.maxJointStep_rad = a.maxStep;
  if (!last.ok()) {
    std::ostringstream os;
    os << last.message << "; " << result.report.restarts << " restarts";
    return fail(last.code, os.str());
  }
  KinematicsResult timed = timeTrajectory(trajectory, result.report);
  if (!timed.ok()) return fail(timed.code, timed.message);
  return result;
}

KinematicsResult LinePlanner::solveAttempt(int restart) {
  Attempt& a = attempt_;
  a.points.clear();
  a.s.clear();
  append(a.start.data(), 0.0);
  a.maxPos = a.maxRot = a.maxStep = 0;
  a.failedWaypoint = 0;
  a.completedFraction = 0;

  // Only the seed of waypoint 1 is perturbed: point 0 is where the arm is. Alternate signs
  // per joint, growing with each restart, kept inside the limits.
  for (size_t j = 0; j < n_; ++j) {
    const double sign = (j % 2 == 0) ? 1.0 : -1.0;
    seed_[j] = std::clamp(a.start[j] + sign * restart * settings_.restartPerturbation,
                          limits_.lower[j], limits_.upper[j]);
  }
  for (size_t i = 1; i <= a.segments; ++i) {
    const double si = a.length * static_cast<double>(i) / static_cast<double>(a.segments);
    const bool goal = i == a.segments;
    const Transform3D target = pathPose(si);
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
    if (!appendContinuous(point(a.count() - 1), a.s.back(), q_.data(), si,
                          solvedDeviation(q_.data(), target), settings_.maxSubdivisions, gap)) {
      a.failedWaypoint = i + 1;
      a.completedFraction = a.s.back() / a.length;
      std::ostringstream os;
      os << "discontinuity between waypoints " << i << " and " << i + 1 << " of " << a.segments + 1
         << ": " << gap.message;
      return KinematicsResult::failure(gap.code, os.str());
    }
  }
  return KinematicsResult::success();
}

bool LinePlanner::appendContinuous(const double* qaIn, double sa, const double* qb, double sb,
                                   Deviation devB, int depth, KinematicsResult& failure) {
  // qaIn may be a point of the attempt, which an append moves: this depth's own copy of it.
  double* qa = scratch_.data() + static_cast<size_t>(depth) * 3 * n_;
  double* mid = qa + n_;
  double* qm = mid + n_;
  std::copy(qaIn, qaIn + n_, qa);
  double step = 0;
  for (size_t j = 0; j < n_; ++j) {
    mid[j] = 0.5 * (qa[j] + qb[j]);
    step = std::max(step, std::fabs(qb[j] - qa[j]));
  }
  const double sm = 0.5 * (sa + sb);
  const Transform3D onPath = pathPose(sm);
  const Deviation devMid = deviation(mid, onPath);
  const double pos = devMid.pos, rot = devMid.rot;
  const bool ok = pos <= settings_.pathTolerance && rot <= settings_.rotationTolerance &&
                  devB.pos <= settings_.pathTolerance && devB.rot <= settings_.rotationTolerance;
  Attempt& a = attempt_;
  if (ok) {
    a.maxPos = std::max({a.maxPos, pos, devB.pos});
    a.maxRot = std::max({a.maxRot, rot, devB.rot});
    a.maxStep = std::max(a.maxStep, step);
    append(qb, sb);
    return true;
  }
  if (depth <= 0) {
    std::ostringstream os;
    os << "the joint-space midpoint is " << pos * 1000 << " mm and " << rot
       << " rad off the line (joint step up to " << step << " rad)";
    failure = KinematicsResult::failure(KinematicsStatus::Discontinuity, os.str());
    return false;
  }
  // Subdivide: solve the path's midpoint from qa and check both halves.
  KinematicsResult r = solver_.ik(onPath, qa, qm, false);
  if (!r.ok()) {
    failure = KinematicsResult::failure(KinematicsStatus::Discontinuity,
                                        "subdividing the step failed: " + r.message);
    return false;
  }
  // qb's deviation is known; only the new point's is computed. The deeper depths' scratch lies
  // below this one's, so qm stays put while they work.
  return appendContinuous(qa, sa, qm, sm, solvedDeviation(qm, onPath), depth - 1, failure) &&
         appendContinuous(point(a.count() - 1), sm, qb, sb, devB, depth - 1, failure);
}

KinematicsResult LinePlanner::timeTrajectory(manipulation_msgs::JointTrajectory& out,
                                             LinearTrajectoryReport& report) {
  const Attempt& a = attempt_;
  const size_t m = a.count();
  std::vector<double>& t = times_;
  t.assign(m, 0.0);
  auto q = [&](size_t i, size_t j) { return a.points[i * n_ + j]; };
  // The profile with (k v, k^2 a) is the same one stretched in time by 1/k.
  auto profileAt = [&](double scale) {
    return TrapezoidProfile(a.length, settings_.maxToolSpeed * scale,
                            settings_.maxToolAcceleration * scale * scale);
  };
  // Times at which a trapezoidal profile along the path reaches each waypoint's parameter.
  auto timeAt = [&](const TrapezoidProfile& profile) {
    for (size_t i = 1; i + 1 < m; ++i) t[i] = profile.timeAt(a.s[i]);
    t[0] = 0;
    t[m - 1] = profile.duration();
  };
  // Worst ratio of finite-difference joint velocity and acceleration to the limits. The arm
  // starts and ends at rest, so the first and last segments count as accelerations from zero.
  // An acceleration's ratio is the square root of acceleration over limit (its time scales
  // with the square): tracked squared, one root at the end.
  velocity_.assign(n_, 0.0);  // of the previous segment
  perVelocity_.resize(n_);
  perAcceleration_.resize(n_);
  for (size_t j = 0; j < n_; ++j) {
    perVelocity_[j] = 1 / (settings_.limitMargin * limits_.maxVelocity[j]);
    perAcceleration_[j] = 1 / (settings_.limitMargin * limits_.maxAcceleration[j]);
  }
  auto worstRatio = [&](size_t& where, size_t& joint, bool& isAcc) {
    double worstV = 0, worstA2 = 0;
    size_t whereV = 0, jointV = 0, whereA = 0, jointA = 0;
    std::fill(velocity_.begin(), velocity_.end(), 0.0);
    for (size_t i = 0; i + 1 < m; ++i) {
      const double dt = t[i + 1] - t[i];
      const double perDt = 1 / dt, perSpan = 1 / (i == 0 ? dt : 0.5 * (t[i + 1] - t[i - 1]));
      const bool stops = i + 2 == m;  // the last segment also stops
      for (size_t j = 0; j < n_; ++j) {
        const double v = (q(i + 1, j) - q(i, j)) * perDt;
        const double rv = std::fabs(v) * perVelocity_[j];
        double a2 = std::fabs(v - velocity_[j]) * perSpan * perAcceleration_[j];
        if (stops) a2 = std::max(a2, std::fabs(v) * perDt * perAcceleration_[j]);
        velocity_[j] = v;
        if (rv > worstV) worstV = rv, whereV = i, jointV = j;
        if (a2 > worstA2) worstA2 = a2, whereA = i, jointA = j;
      }
    }
    const double worstA = std::sqrt(worstA2);
    isAcc = worstA > worstV;
    where = isAcc ? whereA : whereV;
    joint = isAcc ? jointA : jointV;
    return std::max(worstV, worstA);
  };
  // Joint velocities scale by k and accelerations by k^2 with the profile: one correction is
  // exact, a second only absorbs rounding.
  double scale = 1.0;
  size_t where = 0, joint = 0;
  bool isAcc = false;
  for (int iteration = 0; iteration < 5; ++iteration) {
    const TrapezoidProfile profile = profileAt(scale);
    timeAt(profile);
    const double worst = worstRatio(where, joint, isAcc);
    if (worst <= 1.0) {
      report.timeScale = scale;
      report.duration_s = t.back();
      out.joint_names = names_;
      out.points.resize(m);
      // Velocities: the joints' rate along the path (dq/ds, central differences over the
      // evenly spaced path parameter) times the profile's path speed at that time. Central
      // differences in time would be wrong where the points are unevenly spaced in time
      // (accelerating, braking), and a drive interpolating positions and velocities would be
      // asked for accelerations the plan does not have.
      for (size_t i = 0; i < m; ++i) {
        auto& p = out.points[i];
        p.positions.resize(n_);
        p.velocities.assign(n_, 0.0);
        p.time_from_start = t[i];
        const bool inner = i > 0 && i + 1 < m;
        const double speed = inner ? profile.speed(t[i]) : 0.0;
        for (size_t j = 0; j < n_; ++j) {
          p.positions[j] = q(i, j);
          if (inner && a.s[i + 1] > a.s[i - 1])
            p.velocities[j] = (q(i + 1, j) - q(i - 1, j)) / (a.s[i + 1] - a.s[i - 1]) * speed;
        }
      }
      return KinematicsResult::success();
    }
    scale = scale / worst * 0.999;
    if (scale < 1e-4) break;
  }
  std::ostringstream os;
  os << "no timing keeps joint " << joint + 1 << " within its "
     << (isAcc ? "acceleration" : "velocity") << " limit near waypoint " << where + 1
     << " (the line passes too close to a singularity)";
  return KinematicsResult::failure(KinematicsStatus::LimitsExceeded, os.str());
}

}  // namespace star::kinematics
