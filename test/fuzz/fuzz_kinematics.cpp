// Fuzz target: what a caller can hand the kinematics plugins (joint states of any size with
// any doubles, NaN and inf included; any pose; any seed), for FK, IK and straight lines.
// Contracts checked, not only "no crash": a success is finite, within the joint limits and at
// the pose asked for; a failure says why and leaves nothing to send.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "FuzzInput.hpp"
#include "KinematicsPlugins.hpp"
#include "star/Transform3D.hpp"

namespace {

using star::Transform3D;

using starfuzz::contractBroken;

bool withinLimits(const std::vector<double>& q, const star::JointLimits& l) {
  if (q.size() != l.lower.size()) return false;
  for (size_t j = 0; j < q.size(); ++j)
    if (!std::isfinite(q[j]) || q[j] < l.lower[j] - 1e-9 || q[j] > l.upper[j] + 1e-9) return false;
  return true;
}

std::vector<double> joints(starfuzz::FuzzInput& in, size_t count) {
  std::vector<double> q(count);
  for (double& v : q) v = in.plausible(3.5);
  return q;
}

Transform3D pose(starfuzz::FuzzInput& in) {
  const double x = in.plausible(1.5), y = in.plausible(1.5), z = in.plausible(1.5);
  const double r = in.plausible(4), p = in.plausible(4), w = in.plausible(4);
  return Transform3D::fromXYZRPY(x, y, z, r, p, w);
}

double property(star::ArmKinematicsInterface& k, const char* key) {
  const star::PropertyBase* p = k.properties().find(key);
  if (!p) contractBroken("fuzz_kinematics", "a plugin without the documented property");
  return std::strtod(p->valueText().c_str(), nullptr);
}

// How far the tool at q is from the segment a-b (m).
double offLine(star::ArmKinematicsInterface& k, const std::vector<double>& q, const Transform3D& a,
               const Transform3D& b) {
  Transform3D at;
  if (!k.computeDirectKinematics(q, at).ok()) return INFINITY;
  return star::distanceToSegment(at, a, b);
}

// Mostly the arm's 6 joints, sometimes a wrong count.
size_t jointCount(starfuzz::FuzzInput& in) {
  const uint8_t b = in.byte();
  return b < 224 ? 6 : b % 9;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static std::shared_ptr<star::ArmKinematicsInterface> plugins[2];
  static bool started = false;
  if (!started) {
    for (int i = 0; i < 2; ++i) {
      plugins[i] = starfuzz::makeKinematics(starfuzz::kKinematicsPlugins[i]);
      if (!plugins[i])
        contractBroken(starfuzz::kKinematicsPlugins[i], "the shipped plugin does not start");
    }
    started = true;
  }
  starfuzz::FuzzInput in(data, size);
  const uint8_t choice = in.byte();
  const char* name = starfuzz::kKinematicsPlugins[choice & 1];
  star::ArmKinematicsInterface& k = *plugins[choice & 1];
  const star::JointLimits& limits = k.limits();

  switch ((choice >> 1) % 4) {
    case 0: {  // forward kinematics
      const std::vector<double> q = joints(in, jointCount(in));
      Transform3D t;
      const auto r = k.computeDirectKinematics(q, t);
      if (r.ok() && !t.isFinite()) contractBroken(name, "FK succeeded with a non-finite pose");
      if (!r.ok() && r.message.empty()) contractBroken(name, "FK failed without a reason");
      break;
    }
    case 1: {  // inverse kinematics, seeded or not
      const Transform3D target = pose(in);
      const bool seeded = in.byte() & 1;
      const std::vector<double> seed = joints(in, jointCount(in));
      std::vector<double> q;
      const auto r = seeded ? k.computeInverseKinematics(target, q, seed)
                            : k.computeInverseKinematics(target, q);
      if (!r.ok()) {
        if (r.message.empty()) contractBroken(name, "IK failed without a reason");
        break;
      }
      if (!withinLimits(q, limits)) contractBroken(name, "IK answer outside the limits");
      Transform3D reached;
      if (!k.computeDirectKinematics(q, reached).ok())
        contractBroken(name, "FK refuses an IK answer");
      if (star::positionDistance(reached, target) > 1e-4 ||
          star::rotationDistance(reached, target) > 1e-4)
        contractBroken(name, "IK answer is not at the pose");
      break;
    }
    default: {  // a straight line from a joint state (its own pose, or any start) to any goal
      const std::vector<double> last = joints(in, jointCount(in));
      Transform3D start;
      const bool ownPose = in.byte() < 200;
      if (!ownPose || !k.computeDirectKinematics(last, start).ok()) start = pose(in);
      Transform3D goal = pose(in);
      if (in.byte() < 128 && start.isFinite()) {  // often a short line: more of them succeed
        const auto& p = start.position();
        const double dx = in.plausible(0.1), dy = in.plausible(0.1), dz = in.plausible(0.1);
        goal = Transform3D({p[0] + dx, p[1] + dy, p[2] + dz}, start.rotation());
      }
      star::manipulation_msgs::JointTrajectory traj;
      traj.points.resize(3);  // leftovers from an earlier call must not survive a failure
      const auto r = k.computeLinearTrajectory(start, goal, traj, last);
      if (!r.ok()) {
        if (r.message.empty()) contractBroken(name, "a line failed without a reason");
        if (!traj.points.empty()) contractBroken(name, "a failed line left points to send");
        break;
      }
      if (traj.points.empty() || traj.points.front().positions != last)
        contractBroken(name, "a line does not start at lastJointState");
      // What the docs promise of every line (docs/kinematics.md, "Trajectory checks"): within
      // the limits, timed within the velocity limits (so consecutive points are continuous),
      // and every point and joint-space midpoint on the line within PathTolerance.
      const double tolerance = property(k, "PathTolerance") + 1e-9;
      Transform3D lineStart;
      k.computeDirectKinematics(traj.points.front().positions, lineStart);
      double t = -1;
      for (size_t i = 0; i < traj.points.size(); ++i) {
        const auto& p = traj.points[i];
        if (!withinLimits(p.positions, limits)) contractBroken(name, "a line point off limits");
        if (!(p.time_from_start > t)) contractBroken(name, "line times do not increase");
        for (double v : p.velocities)
          if (!std::isfinite(v)) contractBroken(name, "a non-finite velocity");
        if (offLine(k, p.positions, lineStart, goal) > tolerance)
          contractBroken(name, "a line point is off the line");
        if (i > 0) {
          const auto& a = traj.points[i - 1];
          const double dt = p.time_from_start - a.time_from_start;
          std::vector<double> mid(p.positions.size());
          for (size_t j = 0; j < mid.size(); ++j) {
            if (std::fabs(p.positions[j] - a.positions[j]) >
                limits.maxVelocity[j] * dt * (1 + 1e-9) + 1e-12)
              contractBroken(name, "a joint jumps between two points (faster than its limit)");
            mid[j] = 0.5 * (a.positions[j] + p.positions[j]);
          }
          if (offLine(k, mid, lineStart, goal) > tolerance)
            contractBroken(name, "a midpoint between two points is off the line");
        }
        t = p.time_from_start;
      }
      Transform3D end;
      k.computeDirectKinematics(traj.points.back().positions, end);
      if (star::positionDistance(end, goal) > 1e-4 || star::rotationDistance(end, goal) > 1e-4) {
        std::fprintf(stderr, "line of %zu points ends %g m and %g rad from the goal\n",
                     traj.points.size(), star::positionDistance(end, goal),
                     star::rotationDistance(end, goal));
        const auto& sp = start.position();
        const auto& gp = goal.position();
        std::fprintf(stderr, "start %.17g %.17g %.17g goal %.17g %.17g %.17g\nlast", sp[0], sp[1],
                     sp[2], gp[0], gp[1], gp[2]);
        for (double v : last) std::fprintf(stderr, " %.17g", v);
        std::fprintf(stderr, "\nstart R");
        for (double v : start.rotation()) std::fprintf(stderr, " %.17g", v);
        std::fprintf(stderr, "\ngoal R");
        for (double v : goal.rotation()) std::fprintf(stderr, " %.17g", v);
        std::fprintf(stderr, "\n");
        contractBroken(name, "a line does not end at the goal");
      }
    }
  }
  return 0;
}
