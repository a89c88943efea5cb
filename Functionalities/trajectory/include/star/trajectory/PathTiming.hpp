#pragma once
// The timing of a path given as joint-space points along a path parameter s: a rest-to-rest
// profile of s (jerk-limited, or the trapezoid), a cubic spline through the points at the times
// the profile reaches them, and the whole stretched in time until every joint is within its
// velocity, acceleration and jerk limits on the cubic Hermite segments the driver samples
// (exact bounds per segment, not samples). The line planner times its IK points with it, the
// JOINT planner its blended waypoint path: one timing for every path the arm follows.
// Buffers are kept from path to path: one object serves one thread.
#include <cstddef>
#include <vector>

#include "star/JointLimits.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"
#include "star/trajectory/JerkLimitedProfile.hpp"
#include "star/trajectory/RestToRestProfile.hpp"

namespace star::trajectory {

class PathTiming {
 public:
  // Where the last timing pass came nearest to (or beyond) a limit: the point the segment starts
  // at (0-based), the joint and which limit.
  struct Worst {
    size_t where = 0, joint = 0;
    const char* limit = "velocity";
  };

  // The joints' limits (maxJerk empty: no jerk limit) and the fraction of them the timing may use.
  void setJointLimits(const JointLimits& limits, double limitMargin);
  // The path profile's limits along s before any stretching (a jerk that is not finite and > 0:
  // the trapezoid, whose acceleration steps at the ends).
  void setPathLimits(const AxisLimits& limits) { path_ = limits; }

  // The path: n values per point (flat) and the ascending path parameter of each; the caller
  // fills them (at least two points, s strictly ascending from 0).
  std::vector<double>& points() { return points_; }
  std::vector<double>& s() { return s_; }
  size_t count() const { return s_.size(); }
  const double* point(size_t i) const { return points_.data() + i * n_; }

  // Points added where the profile at full scale takes longer than maxPointSpacing (s) to pass
  // from one point to the next (near the ends, where it is slow): a cubic over such a span is
  // not the profile's shape. They lie on the parabola through the three nearest points (as
  // functions of s), or on the chord between the two around them where the parabola leaves a
  // joint's range (setJointLimits' lower and upper).
  void refineSlowSegments(double maxPointSpacing);

  // Stretches the profile until the worst ratio to the limits is at most 1, aiming at `target`
  // (< 1: the room left for rounding). False when no stretch gets there (worst() says where).
  bool time(double target);
  double scale() const { return scale_; }  // of the profile's limits: k v, k^2 a, k^3 j
  double duration() const { return times_.back(); }
  // The worst ratio of the last pass (1: a limit reached) and where it is.
  double worstRatio() const { return lastWorst_; }
  Worst worst();
  // The worst ratio of each segment (from point i to i + 1) of the last pass, as worstRatio():
  // where a path must be slower, and by how much.
  void segmentRatios(std::vector<double>& out);

  // The points, their times and the spline's velocities; joint_names are left as they are.
  void write(manipulation_msgs::JointTrajectory& out) const;

 private:
  RestToRestProfile profileAt(double scale) const;
  void timePoints(const RestToRestProfile& profile);
  void splineVelocities();
  bool withinLimits(size_t joint, double q) const;
  double ratio(Worst* at, std::vector<double>* perSegment = nullptr);

  size_t n_ = 0;
  AxisLimits path_;
  std::vector<double> points_, s_, times_, refinedPoints_, refinedS_;
  // splineVelocities(): n_ velocities a point, and its elimination's coefficient a point
  std::vector<double> velocities_, eliminated_;
  // 1 / the limits the timing may use (perJerk_: 0 without jerk limits)
  std::vector<double> perVelocity_, perAcceleration_, perJerk_;
  std::vector<double> lower_, upper_;  // the joints' range (empty: not known)
  double scale_ = 1, lastWorst_ = 0;
};

}  // namespace star::trajectory
