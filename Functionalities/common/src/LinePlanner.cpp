#include "star/kinematics/LinePlanner.hpp"

#include <kdl/path_line.hpp>
#include <kdl/rotational_interpolation_sa.hpp>
#include <kdl/velocityprofile_trap.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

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

std::string checkJoints(const std::vector<double>& q, const JointLimits& limits, const char* what,
                        double slack) {
  // The message is only built on failure: this runs on every FK and IK call.
  const size_t n = limits.lower.size();
  if (q.size() != n) {
    std::ostringstream os;
    os << what << " has " << q.size() << " joint values, the arm has " << n;
    return os.str();
  }
  for (size_t j = 0; j < n; ++j) {
    if (!std::isfinite(q[j])) {
      std::ostringstream os;
      os << what << ": joint " << j + 1 << " is " << q[j] << " (not a finite number)";
      return os.str();
    }
    if (q[j] < limits.lower[j] - slack || q[j] > limits.upper[j] + slack) {
      std::ostringstream os;
      os << what << ": joint " << j + 1 << " = " << q[j] << " rad is outside its limits ["
         << limits.lower[j] << ", " << limits.upper[j] << "]";
      return os.str();
    }
  }
  return {};
}

struct LinePlanner::Attempt {
  std::unique_ptr<KDL::Path_Line> path;
  KDL::JntArray start;  // lastJointState
  double length = 0;    // path parameter range
  size_t segments = 0;
  std::vector<KDL::JntArray> points;
  std::vector<double> s;
  double maxPos = 0, maxRot = 0, maxStep = 0;
  size_t failedWaypoint = 0;
  double completedFraction = 0;
};

LinePlanner::LinePlanner(ChainSolver& solver, const JointLimits& limits,
                         std::vector<std::string> names)
    : solver_(solver), limits_(limits), names_(std::move(names)), n_(limits.lower.size()) {}

LinePlanner::Deviation LinePlanner::deviation(const KDL::JntArray& q, double s) {
  KDL::Frame actual;
  solver_.fk(q, actual);
  const Transform3D on = fromKdl(pathPose_->Pos(s));
  const Transform3D at = fromKdl(actual);
  return {positionDistance(on, at), rotationDistance(on, at)};
}

LinearTrajectoryResult LinePlanner::plan(const Transform3D& start, const Transform3D& end,
                                         manipulation_msgs::JointTrajectory& trajectory,
                                         const std::vector<double>& lastJointState) {
  LinearTrajectoryResult result;
  auto fail = [&](KinematicsStatus st, std::string why) {
    result.status = st;
    result.message = std::move(why);
    trajectory.points.clear();
    return result;
  };
  if (!start.isFinite()) return fail(KinematicsStatus::InvalidInput, "start pose is not finite");
  if (!end.isFinite()) return fail(KinematicsStatus::InvalidInput, "goal pose is not finite");
  if (std::string bad = checkJoints(lastJointState, limits_, "lastJointState"); !bad.empty())
    return fail(KinematicsStatus::InvalidInput, bad);

  Attempt a;
  a.start.resize(static_cast<unsigned>(n_));
  for (unsigned j = 0; j < n_; ++j) a.start(j) = lastJointState[j];
  KDL::Frame here;
  solver_.fk(a.start, here);
  const Transform3D hereT = fromKdl(here);
  const double startOff = positionDistance(hereT, start);
  const double startRot = rotationDistance(hereT, start);
  if (startOff > settings_.pathTolerance || startRot > settings_.rotationTolerance) {
    std::ostringstream os;
    os << "start pose is " << startOff * 1000 << " mm and " << startRot
       << " rad away from the pose of lastJointState; the line must start where the arm is";
    return fail(KinematicsStatus::InvalidInput, os.str());
  }

  const KDL::Frame goal = toKdl(end);
  const double linear = (goal.p - here.p).Norm();
  const double angular = rotationDistance(hereT, end);
  trajectory.joint_names = names_;
  trajectory.points.clear();
  if (linear < 1e-9 && angular < 1e-9) {  // already there: the arm stays
    trajectory.points.push_back({lastJointState, std::vector<double>(n_, 0.0), 0.0});
    result.report.waypoints = 1;
    result.report.completedFraction = 1;
    return result;
  }

  // Path_Line owns the interpolator it is given (aggregate = true).
  a.path = std::make_unique<KDL::Path_Line>(
      here, goal, new KDL::RotationalInterpolation_SingleAxis(), settings_.eqRadius, true);
  pathPose_ = a.path.get();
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

  KinematicsResult last;
  for (int restart = 0; restart <= settings_.maxRestarts; ++restart) {
    last = solveAttempt(a, restart);
    result.report.restarts = restart;
    if (last.ok()) break;
  }
  pathPose_ = nullptr;
  result.report.failedWaypoint = last.ok() ? 0 : a.failedWaypoint;
  result.report.completedFraction = last.ok() ? 1.0 : a.completedFraction;
  result.report.maxPathDeviation_m = a.maxPos;
  result.report.maxRotationDeviation_rad = a.maxRot;
  result.report.maxJointStep_rad = a.maxStep;
  if (!last.ok()) {
    std::ostringstream os;
    os << last.message << "; " << result.report.restarts << " restarts";
    return fail(last.status, os.str());
  }
  KinematicsResult timed = timeTrajectory(a, trajectory, result.report);
  if (!timed.ok()) return fail(timed.status, timed.message);
  return result;
}

KinematicsResult LinePlanner::solveAttempt(Attempt& a, int restart) {
  a.points.assign(1, a.start);
  a.s.assign(1, 0.0);
  a.maxPos = a.maxRot = a.maxStep = 0;
  a.failedWaypoint = 0;
  a.completedFraction = 0;

  // Only the seed of waypoint 1 is perturbed: point 0 is where the arm is. Alternate signs
  // per joint, growing with each restart, kept inside the limits.
  KDL::JntArray seed = a.start;
  for (unsigned j = 0; j < n_; ++j) {
    const double sign = (j % 2 == 0) ? 1.0 : -1.0;
    seed(j) = std::clamp(seed(j) + sign * restart * settings_.restartPerturbation, limits_.lower[j],
                         limits_.upper[j]);
  }
  KDL::JntArray q(static_cast<unsigned>(n_));
  for (size_t i = 1; i <= a.segments; ++i) {
    const double si = a.length * static_cast<double>(i) / static_cast<double>(a.segments);
    const bool goal = i == a.segments;
    KinematicsResult r = solver_.ik(a.path->Pos(si), i == 1 ? seed : a.points.back(), q, goal);
    if (!r.ok()) {
      a.failedWaypoint = i + 1;  // 1-based, the start being waypoint 1
      a.completedFraction = a.s.back() / a.length;
      std::ostringstream os;
      os << "waypoint " << i + 1 << " of " << a.segments + 1 << " (at " << 100.0 * si / a.length
         << "% of the line): " << r.message;
      return KinematicsResult::failure(r.status, os.str());
    }
    KinematicsResult gap;
    if (!appendContinuous(a, a.points.back(), a.s.back(), q, si, deviation(q, si),
                          settings_.maxSubdivisions, gap)) {
      a.failedWaypoint = i + 1;
      a.completedFraction = a.s.back() / a.length;
      std::ostringstream os;
      os << "discontinuity between waypoints " << i << " and " << i + 1 << " of " << a.segments + 1
         << ": " << gap.message;
      return KinematicsResult::failure(gap.status, os.str());
    }
  }
  return KinematicsResult::success();
}

bool LinePlanner::appendContinuous(Attempt& a, KDL::JntArray qa, double sa, const KDL::JntArray& qb,
                                   double sb, Deviation devB, int depth,
                                   KinematicsResult& failure) {
  KDL::JntArray mid(static_cast<unsigned>(n_));
  double step = 0;
  for (unsigned j = 0; j < n_; ++j) {
    mid(j) = 0.5 * (qa(j) + qb(j));
    step = std::max(step, std::fabs(qb(j) - qa(j)));
  }
  const double sm = 0.5 * (sa + sb);
  const Deviation devMid = deviation(mid, sm);
  const double pos = devMid.pos, rot = devMid.rot;
  const bool ok = pos <= settings_.pathTolerance && rot <= settings_.rotationTolerance &&
                  devB.pos <= settings_.pathTolerance && devB.rot <= settings_.rotationTolerance;
  if (ok) {
    a.maxPos = std::max({a.maxPos, pos, devB.pos});
    a.maxRot = std::max({a.maxRot, rot, devB.rot});
    a.maxStep = std::max(a.maxStep, step);
    a.points.push_back(qb);
    a.s.push_back(sb);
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
  KDL::JntArray qm(static_cast<unsigned>(n_));
  KinematicsResult r = solver_.ik(a.path->Pos(sm), qa, qm, false);
  if (!r.ok()) {
    failure = KinematicsResult::failure(KinematicsStatus::Discontinuity,
                                        "subdividing the step failed: " + r.message);
    return false;
  }
  // qb's deviation is known; only the new point's is computed.
  return appendContinuous(a, qa, sa, qm, sm, deviation(qm, sm), depth - 1, failure) &&
         appendContinuous(a, a.points.back(), sm, qb, sb, devB, depth - 1, failure);
}

KinematicsResult LinePlanner::timeTrajectory(Attempt& a, manipulation_msgs::JointTrajectory& out,
                                             LinearTrajectoryReport& report) {
  const size_t m = a.points.size();
  std::vector<double> t(m, 0.0);
  // Times at which a trapezoidal profile along the path reaches each waypoint's parameter.
  auto timeAt = [&](double scale) {
    KDL::VelocityProfile_Trap profile(settings_.maxToolSpeed * scale,
                                      settings_.maxToolAcceleration * scale * scale);
    profile.SetProfile(0.0, a.length);
    const double total = profile.Duration();
    for (size_t i = 0; i < m; ++i) {
      double lo = 0, hi = total;
      for (int it = 0; it < 60 && hi - lo > 1e-12; ++it) {  // Pos() is monotonic in time
        const double mid = 0.5 * (lo + hi);
        (profile.Pos(mid) < a.s[i] ? lo : hi) = mid;
      }
      t[i] = i + 1 == m ? total : 0.5 * (lo + hi);
    }
    t[0] = 0;
  };
  // Worst ratio of finite-difference joint velocity and acceleration to the limits. The arm
  // starts and ends at rest, so the first and last segments count as accelerations from zero.
  auto worstRatio = [&](size_t& where, size_t& joint, bool& isAcc) {
    double worst = 0;
    for (size_t i = 0; i + 1 < m; ++i) {
      const double dt = t[i + 1] - t[i];
      for (unsigned j = 0; j < n_; ++j) {
        const double v = (a.points[i + 1](j) - a.points[i](j)) / dt;
        const double vmax = settings_.limitMargin * limits_.maxVelocity[j];
        const double amax = settings_.limitMargin * limits_.maxAcceleration[j];
        const double rv = std::fabs(v) / vmax;
        const double vPrev =
            i == 0 ? 0.0 : (a.points[i](j) - a.points[i - 1](j)) / (t[i] - t[i - 1]);
        const double span = i == 0 ? dt : 0.5 * (t[i + 1] - t[i - 1]);
        double ra = std::sqrt(std::fabs(v - vPrev) / span / amax);
        if (i + 2 == m)  // the last segment also stops
          ra = std::max(ra, std::sqrt(std::fabs(v) / dt / amax));
        if (rv > worst) worst = rv, where = i, joint = j, isAcc = false;
        if (ra > worst) worst = ra, where = i, joint = j, isAcc = true;
      }
    }
    return worst;
  };
  // The profile with (k v, k^2 a) is the same one stretched in time by 1/k, so the joint
  // velocities scale by k and the accelerations by k^2: one correction is exact, a second
  // only absorbs rounding.
  double scale = 1.0;
  size_t where = 0, joint = 0;
  bool isAcc = false;
  for (int iteration = 0; iteration < 5; ++iteration) {
    timeAt(scale);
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
      KDL::VelocityProfile_Trap profile(settings_.maxToolSpeed * scale,
                                        settings_.maxToolAcceleration * scale * scale);
      profile.SetProfile(0.0, a.length);
      for (size_t i = 0; i < m; ++i) {
        auto& p = out.points[i];
        p.positions.resize(n_);
        p.velocities.assign(n_, 0.0);
        p.time_from_start = t[i];
        const double speed = i > 0 && i + 1 < m ? profile.Vel(t[i]) : 0.0;
        for (unsigned j = 0; j < n_; ++j) {
          p.positions[j] = a.points[i](j);
          if (i > 0 && i + 1 < m && a.s[i + 1] > a.s[i - 1])
            p.velocities[j] =
                (a.points[i + 1](j) - a.points[i - 1](j)) / (a.s[i + 1] - a.s[i - 1]) * speed;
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
