#include "star/trajectory/PathTiming.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace star::trajectory {

void PathTiming::setJointLimits(const JointLimits& limits, double limitMargin) {
  n_ = limits.maxVelocity.size();
  perVelocity_.resize(n_);
  perAcceleration_.resize(n_);
  perJerk_.assign(n_, 0.0);
  lower_ = limits.lower;
  upper_ = limits.upper;
  const bool jerkLimited = limits.maxJerk.size() == n_;
  for (size_t j = 0; j < n_; ++j) {
    perVelocity_[j] = 1 / (limitMargin * limits.maxVelocity[j]);
    perAcceleration_[j] = 1 / (limitMargin * limits.maxAcceleration[j]);
    if (jerkLimited) perJerk_[j] = 1 / (limitMargin * limits.maxJerk[j]);
  }
}

// The profile with (k v, k^2 a, k^3 j) is the same one stretched in time by 1/k.
RestToRestProfile PathTiming::profileAt(double scale) const {
  const bool jerkLimited = std::isfinite(path_.jerk) && path_.jerk > 0;
  const double jerk =
      jerkLimited ? path_.jerk * scale * scale * scale : std::numeric_limits<double>::infinity();
  return RestToRestProfile(s_.back(),
                           {path_.velocity * scale, path_.acceleration * scale * scale, jerk});
}

// times_: when `profile` reaches each point's path parameter.
void PathTiming::timePoints(const RestToRestProfile& profile) {
  const size_t m = count();
  times_.resize(m);
  if (m > 2) profile.timesAt(s_.data() + 1, m - 2, times_.data() + 1);
  times_[0] = 0;
  times_[m - 1] = profile.duration();
}

bool PathTiming::withinLimits(size_t joint, double q) const {
  return joint >= lower_.size() || joint >= upper_.size() ||
         (q >= lower_[joint] && q <= upper_[joint]);
}

// The waypoints may be far apart in time near the ends, where the profile is slow (the first
// 2 mm of a line take 134 ms at a path jerk of 5 m/s^3). A cubic over such a span is not the
// profile's shape: it would start the motion with an acceleration the profile does not have, a
// jerk from rest the driver refuses. So points are added in between, maxPointSpacing of the
// profile's time apart at full scale (a slower timing stretches the profile and the points
// alike, so the spacing stays right relative to it). They lie on the parabola in joint space
// through the three nearest points, not solved anew: there they are microns apart, and a
// solver's answer has more noise than that, which the spline's jerk would magnify.
void PathTiming::refineSlowSegments(double maxPointSpacing) {
  const size_t m = count();
  const RestToRestProfile profile = profileAt(1.0);
  timePoints(profile);
  refinedPoints_.clear();
  refinedS_.clear();
  auto keep = [&](size_t i) {
    refinedPoints_.insert(refinedPoints_.end(), point(i), point(i) + n_);
    refinedS_.push_back(s_[i]);
  };
  for (size_t i = 0; i + 1 < m; ++i) {
    keep(i);
    const double span = times_[i + 1] - times_[i];
    const int parts = static_cast<int>(std::ceil(span / maxPointSpacing - 1e-9));
    if (parts < 2 || m < 3) continue;
    const size_t k0 = i == 0 ? 0 : i - 1;  // the three points k0, k0 + 1, k0 + 2
    const double s0 = s_[k0], s1 = s_[k0 + 1], s2 = s_[k0 + 2];
    for (int k = 1; k < parts; ++k) {
      const double s = profile.position(times_[i] + span * k / parts);
      // Lagrange's weights of the three points at s.
      const double w0 = (s - s1) * (s - s2) / ((s0 - s1) * (s0 - s2));
      const double w1 = (s - s0) * (s - s2) / ((s1 - s0) * (s1 - s2));
      const double w2 = (s - s0) * (s - s1) / ((s2 - s0) * (s2 - s1));
      const size_t at = refinedPoints_.size();
      bool within = true;
      for (size_t j = 0; j < n_; ++j) {
        const double q = w0 * point(k0)[j] + w1 * point(k0 + 1)[j] + w2 * point(k0 + 2)[j];
        within = within && withinLimits(j, q);
        refinedPoints_.push_back(q);
      }
      // A parabola bends past its points: where the three lie close to a limit and turn fast
      // (a wrist near its singularity), it left the joint's range (14 mrad, found by fuzzing
      // the closed-form plugin's lines). The chord between the segment's two points, which the
      // planner checked against the line, stays inside.
      if (!within) {
        const double f = (s - s_[i]) / (s_[i + 1] - s_[i]);
        for (size_t j = 0; j < n_; ++j)
          refinedPoints_[at + j] = point(i)[j] + f * (point(i + 1)[j] - point(i)[j]);
      }
      refinedS_.push_back(s);
    }
  }
  keep(m - 1);
  std::swap(points_, refinedPoints_);
  std::swap(s_, refinedS_);
}

// The velocities at the points that make the Hermite segments between them one cubic spline,
// so that the acceleration is continuous at every inner point. With any other velocities
// (central differences, say) it jumps at each point, and a driver sampling every period would see
// each jump as a jerk of jump / period. At the ends the motion is at rest with no acceleration,
// as the path profile is: the first and last segments are the cubics that start (end) so,
// v[1] = 3 slope[0] and v[m-2] = 3 slope[m-2], and the spline is C2 at every point between
// (refineSlowSegments() makes those end segments short, so the two points where it is only C1
// differ by little). The tridiagonal system is the same for every joint: its elimination is done
// once, for all of them. Fewer than five points, or a trapezoid profile: a spline clamped at
// rest.
void PathTiming::splineVelocities() {
  const size_t m = count();
  const std::vector<double>& t = times_;
  velocities_.assign(m * n_, 0.0);
  eliminated_.assign(m, 0.0);
  if (m < 3) return;
  // The end segments start and end without acceleration when the path profile does (the
  // trapezoid steps its acceleration there).
  const bool restful = m >= 5 && std::isfinite(path_.jerk) && path_.jerk > 0;
  const size_t first = restful ? 2 : 1, last = m - 1 - first;  // the unknown velocities
  if (restful)
    for (size_t j = 0; j < n_; ++j) {
      velocities_[n_ + j] = 3 * (point(1)[j] - point(0)[j]) / (t[1] - t[0]);
      velocities_[(m - 2) * n_ + j] =
          3 * (point(m - 1)[j] - point(m - 2)[j]) / (t[m - 1] - t[m - 2]);
    }
  // Row i: v[i-1] / h[i-1] + 2 v[i] (1 / h[i-1] + 1 / h[i]) + v[i+1] / h[i] =
  // 3 (slope[i-1] / h[i-1] + slope[i] / h[i]); the known v[first-1] and v[last+1] go right.
  for (size_t i = first; i <= last; ++i) {
    const double perA = 1 / (t[i] - t[i - 1]), perB = 1 / (t[i + 1] - t[i]);
    const double lower = i > first ? perA : 0.0;
    const double pivot = 2 * (perA + perB) - lower * eliminated_[i - 1];
    eliminated_[i] = perB / pivot;  // the upper coefficient after elimination
    double* v = velocities_.data() + i * n_;
    const double* vPrev = v - n_;
    for (size_t j = 0; j < n_; ++j) {
      double rhs = 3 * ((point(i)[j] - point(i - 1)[j]) * perA * perA +
                        (point(i + 1)[j] - point(i)[j]) * perB * perB);
      if (i == first) rhs -= perA * vPrev[j];
      if (i == last) rhs -= perB * v[j + n_];
      v[j] = (rhs - lower * vPrev[j]) / pivot;
    }
  }
  for (size_t i = last; i > first; --i) {  // back substitution
    double* v = velocities_.data() + (i - 1) * n_;
    for (size_t j = 0; j < n_; ++j) v[j] -= eliminated_[i - 1] * v[j + n_];
  }
}

// The worst ratio to the limits of each joint's velocity, acceleration and jerk on the cubic
// Hermite segments that the driver samples between the points (their positions and the
// velocities write() gives them), as a time scale: v / V, sqrt(a / A), cbrt(j / J), since the
// profile stretched in time by 1/k scales them by k, k^2 and k^3. Exact, not sampled: on a
// segment the jerk is constant, the acceleration linear (extreme at the ends) and the velocity
// quadratic (extreme at an end or where the acceleration crosses zero). With `at`, also where the
// worst is, for a message: the passes that decide the scale keep their loop free of that.
double PathTiming::ratio(Worst* at, std::vector<double>* perSegment) {
  const size_t m = count();
  const std::vector<double>& t = times_;
  double worstV = 0, worstA = 0, worstJ = 0;  // the last two as a / A and j / J: roots at the end
  Worst atV, atA{0, 0, "acceleration"}, atJ{0, 0, "jerk"};
  if (perSegment) perSegment->assign(m - 1, 0.0);
  for (size_t i = 0; i + 1 < m; ++i) {
    const double h = t[i + 1] - t[i], perH = 1 / h;
    const double* q0 = point(i);
    const double* q1 = point(i + 1);
    for (size_t j = 0; j < n_; ++j) {
      const double v0 = velocities_[i * n_ + j], v1 = velocities_[(i + 1) * n_ + j];
      const double slope = (q1[j] - q0[j]) * perH;
      const double a0 = (6 * slope - 4 * v0 - 2 * v1) * perH;
      const double a1 = (-6 * slope + 2 * v0 + 4 * v1) * perH;
      const double jerk = (a1 - a0) * perH;
      double v = std::max(std::fabs(v0), std::fabs(v1));
      if (a0 * a1 < 0) v = std::max(v, std::fabs(v0 - 0.5 * a0 * a0 / jerk));
      const double rv = v * perVelocity_[j];
      const double ra = std::max(std::fabs(a0), std::fabs(a1)) * perAcceleration_[j];
      const double rj = std::fabs(jerk) * perJerk_[j];
      if (at) {
        if (rv > worstV) atV = {i, j, "velocity"};
        if (ra > worstA) atA = {i, j, "acceleration"};
        if (rj > worstJ) atJ = {i, j, "jerk"};
      }
      worstV = std::max(worstV, rv);
      worstA = std::max(worstA, ra);
      worstJ = std::max(worstJ, rj);
      if (perSegment)
        (*perSegment)[i] = std::max({(*perSegment)[i], rv, std::sqrt(ra), std::cbrt(rj)});
    }
  }
  const double ratioA = std::sqrt(worstA), ratioJ = std::cbrt(worstJ);
  if (at) *at = ratioJ > std::max(worstV, ratioA) ? atJ : ratioA > worstV ? atA : atV;
  return std::max({worstV, ratioA, ratioJ});
}

void PathTiming::segmentRatios(std::vector<double>& out) { ratio(nullptr, &out); }

PathTiming::Worst PathTiming::worst() {
  Worst at;
  ratio(&at);
  return at;
}

bool PathTiming::time(double target) {
  // Joint velocities scale by k, accelerations by k^2 and jerks by k^3 with the profile: one
  // correction is exact, a second only absorbs rounding.
  double scale = 1.0;
  for (int iteration = 0; iteration < 5; ++iteration) {
    timePoints(profileAt(scale));
    splineVelocities();
    lastWorst_ = ratio(nullptr);
    // guard: line-timing
    // loosened: lastWorst_ <= 1.0 => lastWorst_ <= 2.0
    if (lastWorst_ <= 1.0) {
      scale_ = scale;
      return true;
    }
    scale = scale / lastWorst_ * target;
    if (scale < 1e-4) break;
  }
  return false;
}

void PathTiming::write(manipulation_msgs::JointTrajectory& out) const {
  const size_t m = count();
  out.points.resize(m);
  for (size_t i = 0; i < m; ++i) {
    auto& p = out.points[i];
    p.positions.assign(point(i), point(i) + n_);
    p.velocities.assign(velocities_.begin() + static_cast<std::ptrdiff_t>(i * n_),
                        velocities_.begin() + static_cast<std::ptrdiff_t>((i + 1) * n_));
    p.time_from_start = times_[i];
  }
}

}  // namespace star::trajectory
