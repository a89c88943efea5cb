#include "star/planning/BlendedPath.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "star/planning/CollisionCheck.hpp"
#include "star/planning/JointPath.hpp"
#include "star/trajectory/PathTiming.hpp"

namespace star::planning {

namespace {

using Path = std::vector<std::vector<double>>;
using manipulation_msgs::JointTrajectory;
using trajectory::AxisLimits;
using trajectory::PathTiming;

// A blend takes up to this share of each neighbouring segment: two blends on one segment never
// overlap, and a straight piece stays between them.
constexpr double kBlendShare = 0.45;
// Path length between the points of a stretch (in the joint space scaled by the velocity limits:
// about 5 ms apart at full speed), so that the spline follows a blend's curve closely and the
// point spacing does not jump where a straight piece meets a blend.
constexpr double kPointSpacing = 0.005;
// A corner that turns back further than this (cosine of the angle between the segments) stops:
// the blend would pass the corner at almost no speed anyway.
constexpr double kTurnsBack = -0.95;

double length(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (size_t j = 0; j < a.size(); ++j) d += (b[j] - a[j]) * (b[j] - a[j]);
  return std::sqrt(d);
}

// The path length between two configurations in the joint space scaled by the velocity limits
// (each joint in units of what it moves in a second at its limit): smooth along a curve, unlike
// the largest joint's share, whose switching from one joint to another would put kinks into the
// speed of every joint.
double scaledDistance(const double* a, const double* b, const JointLimits& limits, size_t n) {
  double d = 0;
  for (size_t j = 0; j < n; ++j) {
    const double x = (b[j] - a[j]) / limits.maxVelocity[j];
    d += x * x;
  }
  return std::sqrt(d);
}

// Unit direction of segment i (from waypoint i to i + 1).
std::vector<double> direction(const Path& w, size_t i) {
  std::vector<double> u(w[i].size());
  const double l = length(w[i], w[i + 1]);
  for (size_t j = 0; j < u.size(); ++j) u[j] = (w[i + 1][j] - w[i][j]) / l;
  return u;
}

// The points of one stretch, flat, with their path length and the corner each belongs to.
struct StretchPoints {
  const JointLimits& limits;
  size_t n;
  std::vector<double> q, length;
  std::vector<int> tags;
  const double* at(size_t i) const { return q.data() + i * n; }
  size_t count() const { return length.size(); }
  void add(const double* p, int tag) {
    const double d = length.empty() ? 0.0 : scaledDistance(at(count() - 1), p, limits, n);
    if (!length.empty() && d < 1e-12) return;  // the same point again (where two pieces join)
    length.push_back(length.empty() ? 0.0 : length.back() + d);
    q.insert(q.end(), p, p + n);
    tags.push_back(tag);
  }
};

// From a (already added) to b, straight; its first half belongs to corner tagA, the second to
// tagB.
void addStraight(StretchPoints& p, const std::vector<double>& a, const std::vector<double>& b,
                 int tagA, int tagB) {
  const double d = scaledDistance(a.data(), b.data(), p.limits, p.n);
  const int parts = std::max(1, static_cast<int>(std::ceil(d / kPointSpacing)));
  std::vector<double> q(p.n);
  for (int k = 1; k <= parts; ++k) {
    const double f = static_cast<double>(k) / parts;
    for (size_t j = 0; j < p.n; ++j) q[j] = k == parts ? b[j] : a[j] + f * (b[j] - a[j]);
    p.add(q.data(), 2 * k <= parts ? tagA : tagB);
  }
}

// The blend at corner w: the quintic Bezier curve from w - r uIn to w + r uOut whose control
// points lie on the two segments, a third of r apart. It is tangent to both segments, its
// second derivative is zero where it joins them (no step of curvature, so none of
// acceleration), and it lies inside the triangle of its ends and the corner.
void addBlend(StretchPoints& p, const std::vector<double>& w, const std::vector<double>& uIn,
              const std::vector<double>& uOut, double r, int tag) {
  const size_t n = p.n;
  std::vector<double> b(6 * n);
  static constexpr double kAlong[6] = {-1.0, -2.0 / 3, -1.0 / 3, 1.0 / 3, 2.0 / 3, 1.0};
  for (size_t i = 0; i < 6; ++i)
    for (size_t j = 0; j < n; ++j) b[i * n + j] = w[j] + kAlong[i] * r * (i < 3 ? uIn[j] : uOut[j]);
  const double d = scaledDistance(b.data(), w.data(), p.limits, n) +
                   scaledDistance(w.data(), b.data() + 5 * n, p.limits, n);
  const int parts = std::max(16, static_cast<int>(std::ceil(d / kPointSpacing)));
  static constexpr double kBinomial[6] = {1, 5, 10, 10, 5, 1};
  std::vector<double> q(n);
  for (int k = 1; k <= parts; ++k) {
    const double t = static_cast<double>(k) / parts;
    std::fill(q.begin(), q.end(), 0.0);
    for (size_t i = 0; i < 6; ++i) {
      const double weight = kBinomial[i] * std::pow(t, static_cast<double>(i)) *
                            std::pow(1 - t, static_cast<double>(5 - i));
      for (size_t j = 0; j < n; ++j) q[j] += weight * b[i * n + j];
    }
    p.add(q.data(), tag);
  }
}

double blendRadius(const Path& w, size_t k) {
  return kBlendShare * std::min(length(w[k - 1], w[k]), length(w[k], w[k + 1]));
}

// The stretch's geometry: straight pieces and a blend at every waypoint between a and b.
StretchPoints stretchPoints(const Path& w, size_t a, size_t b, const JointLimits& limits) {
  StretchPoints p{limits, w[a].size(), {}, {}, {}};
  p.add(w[a].data(), static_cast<int>(a + 1));  // the stretch's first corner
  std::vector<double> from = w[a], to(w[a].size());
  for (size_t i = a; i < b; ++i) {
    const std::vector<double> u = direction(w, i);
    const bool blendAfter = i + 1 < b;
    const double r = blendAfter ? blendRadius(w, i + 1) : 0.0;
    for (size_t j = 0; j < to.size(); ++j) to[j] = blendAfter ? w[i + 1][j] - r * u[j] : w[b][j];
    // Its first half belongs to the blend before it, the second to the one after (either when
    // there is one only).
    const int prev = i > a ? static_cast<int>(i) : -1;
    const int next = blendAfter ? static_cast<int>(i + 1) : -1;
    addStraight(p, from, to, prev >= 0 ? prev : next, next >= 0 ? next : prev);
    if (!blendAfter) break;
    const std::vector<double> uOut = direction(w, i + 1);
    addBlend(p, w[i + 1], u, uOut, r, static_cast<int>(i + 1));
    for (size_t j = 0; j < from.size(); ++j) from[j] = w[i + 1][j] + r * uOut[j];
  }
  return p;
}

// The fastest constant speed along the path (scaled length per second) at each point that keeps
// every joint within its velocity, acceleration and jerk limits there: dq/dl v <= V,
// d2q/dl2 v^2 <= A, d3q/dl3 v^3 <= J, with the derivatives by the path length l taken as divided
// differences of the points.
std::vector<double> speedCaps(const StretchPoints& p, const JointLimits& limits, double margin) {
  const size_t m = p.count(), n = p.n;
  const bool jerkLimited = limits.maxJerk.size() == n;
  std::vector<double> cap(m, INFINITY);
  const std::vector<double>& l = p.length;
  for (size_t i = 0; i + 1 < m; ++i)
    for (size_t j = 0; j < n; ++j) {
      const double d12 = (p.at(i + 1)[j] - p.at(i)[j]) / (l[i + 1] - l[i]);
      double c = margin * limits.maxVelocity[j] / std::max(std::fabs(d12), 1e-12);
      if (i >= 1 && i + 2 < m) {
        const double d01 = (p.at(i)[j] - p.at(i - 1)[j]) / (l[i] - l[i - 1]);
        const double d23 = (p.at(i + 2)[j] - p.at(i + 1)[j]) / (l[i + 2] - l[i + 1]);
        const double dd0 = 2 * (d12 - d01) / (l[i + 1] - l[i - 1]);
        const double dd1 = 2 * (d23 - d12) / (l[i + 2] - l[i]);
        const double ddd = 3 * (dd1 - dd0) / (l[i + 2] - l[i - 1]);
        c = std::min(c, std::sqrt(margin * limits.maxAcceleration[j] /
                                  std::max({std::fabs(dd0), std::fabs(dd1), 1e-12})));
        if (jerkLimited)
          c = std::min(c, std::cbrt(margin * limits.maxJerk[j] / std::max(std::fabs(ddd), 1e-12)));
      }
      for (size_t k = i > 0 ? i - 1 : 0; k <= std::min(i + 2, m - 1); ++k)
        cap[k] = std::min(cap[k], c);
    }
  return cap;
}

// The area under v (a function of the path length l, linear between the points) from 0 to x.
double areaTo(const std::vector<double>& v, const std::vector<double>& l,
              const std::vector<double>& area, double x) {
  const size_t i = static_cast<size_t>(std::upper_bound(l.begin(), l.end(), x) - l.begin());
  if (i == 0) return 0;
  if (i >= l.size()) return area.back();
  const double f = (x - l[i - 1]) / (l[i] - l[i - 1]);
  const double at = v[i - 1] + f * (v[i] - v[i - 1]);
  return area[i - 1] + 0.5 * (v[i - 1] + at) * (x - l[i - 1]);
}

// v averaged over w on either side of each point (less near the ends), exactly (v linear between
// the points): a running mean whose slope changes by little from point to point, not by the
// steps a mean of whole points would make as they enter and leave the window.
std::vector<double> averaged(const std::vector<double>& v, const std::vector<double>& l, double w) {
  const size_t m = v.size();
  std::vector<double> area(m, 0.0), out(m);
  for (size_t i = 1; i < m; ++i)
    area[i] = area[i - 1] + 0.5 * (v[i] + v[i - 1]) * (l[i] - l[i - 1]);
  for (size_t i = 0; i < m; ++i) {
    const double half = std::min({w, l[i] - l.front(), l.back() - l[i]});
    out[i] = half > 0
                 ? (areaTo(v, l, area, l[i] + half) - areaTo(v, l, area, l[i] - half)) / (2 * half)
                 : v[i];
  }
  return out;
}

// The smallest of v within w of each point.
std::vector<double> lowestNear(const std::vector<double>& v, const std::vector<double>& l,
                               double w) {
  const size_t m = v.size();
  std::vector<double> out(m);
  for (size_t i = 0; i < m; ++i) {
    double low = v[i];
    for (size_t k = i; k > 0 && l[i] - l[k - 1] <= w; --k) low = std::min(low, v[k - 1]);
    for (size_t k = i + 1; k < m && l[k] - l[i] <= w; ++k) low = std::min(low, v[k]);
    out[i] = low;
  }
  return out;
}

// A speed along the path at most `cap` everywhere that changes by at most `acceleration` (scaled
// length per s^2) along it, and has no kink: the fastest such (a pass forward and
// one back, as a time-optimal parameterisation bounds its velocity), then rounded off over w (the
// smallest within w, averaged over w: each average is of values at most the cap at the middle). The
// arm slows down before a blend over the length it needs, and speeds up after it.
std::vector<double> smoothBelow(std::vector<double> v, const std::vector<double>& l,
                                double acceleration, double w) {
  const size_t m = v.size();
  for (size_t i = 1; i < m; ++i)
    v[i] = std::min(v[i], std::sqrt(v[i - 1] * v[i - 1] + 2 * acceleration * (l[i] - l[i - 1])));
  for (size_t i = m - 1; i > 0; --i)
    v[i - 1] = std::min(v[i - 1], std::sqrt(v[i] * v[i] + 2 * acceleration * (l[i] - l[i - 1])));
  return averaged(lowestNear(v, l, w), l, w);
}

// How fast the speed along the path may change (scaled length per s^2): along the path, joint j
// accelerates by dq_j/dl times it, and dq_j/dl is at most its velocity limit (scaled lengths),
// so the joint with the least acceleration per velocity bounds it.
double pathAcceleration(const JointLimits& limits, double margin) {
  double a = INFINITY;
  for (size_t j = 0; j < limits.maxAcceleration.size(); ++j)
    a = std::min(a, margin * limits.maxAcceleration[j] / limits.maxVelocity[j]);
  return a;
}

// The path parameter the stretch is timed along: the time at the speed v, so that the profile's
// cruise at ds/dt = 1 slows down through each blend by as much as it needs. Returns the
// profile's own limits (at full scale): what the joints allow at the speed of each point.
AxisLimits parameterise(const StretchPoints& p, const std::vector<double>& v,
                        const JointLimits& limits, double margin, std::vector<double>& s) {
  const bool jerkLimited = limits.maxJerk.size() == p.n;
  const size_t m = p.count();
  s.assign(m, 0.0);
  AxisLimits out{1.0, INFINITY, jerkLimited ? INFINITY : 0.0};
  for (size_t i = 0; i + 1 < m; ++i) {
    const double dl = p.length[i + 1] - p.length[i];
    s[i + 1] = s[i] + 0.5 * (1 / v[i] + 1 / v[i + 1]) * dl;
    for (size_t j = 0; j < p.n; ++j) {
      const double rate = std::fabs(p.at(i + 1)[j] - p.at(i)[j]) / dl * v[i];  // dq/ds
      if (rate < 1e-12) continue;
      out.acceleration = std::min(out.acceleration, margin * limits.maxAcceleration[j] / rate);
      if (jerkLimited) out.jerk = std::min(out.jerk, margin * limits.maxJerk[j] / rate);
    }
  }
  return out;
}

// The length over which the speed is rounded off: as long as the path acceleration takes to
// build up at the jerk limits.
double roundingLength(const JointLimits& limits, double margin) {
  double w = 1e-3;
  if (limits.maxJerk.size() == limits.maxAcceleration.size())
    for (size_t j = 0; j < limits.maxJerk.size(); ++j)
      w = std::max(w, margin * limits.maxAcceleration[j] / limits.maxJerk[j]);
  return w;
}

// Where the last timing was beyond the limits at full scale (the ratio of its segments over the
// scale it needed), the caps of the points are lowered by as much: so the next one slows down
// there, not everywhere. False when no segment was.
bool lowerCaps(PathTiming& timing, const std::vector<double>& sRaw, const std::vector<double>& v,
               std::vector<double>& caps) {
  std::vector<double> ratios;
  timing.segmentRatios(ratios);
  bool lowered = false;
  size_t k = 0;
  for (size_t i = 0; i < ratios.size(); ++i) {
    const double over = ratios[i] / timing.scale();
    while (k + 1 < sRaw.size() && sRaw[k + 1] <= timing.s()[i]) ++k;
    if (over <= 1.0 + 1e-9 || k + 1 >= sRaw.size()) continue;
    caps[k] = std::min(caps[k], v[k] / over);
    caps[k + 1] = std::min(caps[k + 1], v[k + 1] / over);
    lowered = true;
  }
  return lowered;
}

// The fastest timing of a stretch found so far, with each point's corner.
struct BestTiming {
  double duration = INFINITY;
  JointTrajectory trajectory;
  std::vector<int> tags;
};

// Timings of the stretch's points with the speed along the path changing by at most
// `acceleration`: the speed caps are lowered where a timing was beyond the limits before the
// timing stretched it uniformly, a few times; the fastest into `best`.
void timeStretch(const StretchPoints& p, const JointLimits& limits, double margin, double dt,
                 double acceleration, BestTiming& best) {
  constexpr int kPasses = 4;
  const double rounding = roundingLength(limits, margin);
  std::vector<double> caps = speedCaps(p, limits, margin), sRaw;
  PathTiming timing;
  timing.setJointLimits(limits, margin);
  for (int pass = 0; pass < kPasses; ++pass) {
    const std::vector<double> v = smoothBelow(caps, p.length, acceleration, rounding);
    timing.points() = p.q;
    timing.setPathLimits(parameterise(p, v, limits, margin, timing.s()));
    sRaw = timing.s();
    timing.refineSlowSegments(dt);
    if (!timing.time(1 - 1e-6)) return;
    if (timing.duration() < best.duration) {
      best.duration = timing.duration();
      timing.write(best.trajectory);
      // A refined point belongs to the corner of the point before it.
      best.tags.clear();
      size_t k = 0;
      for (double s : timing.s()) {
        while (k + 1 < sRaw.size() && sRaw[k + 1] <= s) ++k;
        best.tags.push_back(p.tags[k]);
      }
    }
    if (timing.scale() > 0.99 || !lowerCaps(timing, sRaw, v, caps)) return;
  }
}

// The stretch from waypoint a to b (a stop at each end) blended at every waypoint between; the
// trajectory's points and their corners. How fast the speed along the path may change decides
// how much of the jerk the slowing down for a blend takes and how much is left for the blend's
// curve: the fastest of a few shares of the path acceleration. False when no timing keeps within
// the limits.
bool blendStretch(const Path& w, size_t a, size_t b, const JointLimits& limits, double margin,
                  double dt, JointTrajectory& out, std::vector<int>& tags) {
  static constexpr double kAccelerationShares[] = {1.0, 0.7, 0.5};
  const StretchPoints p = stretchPoints(w, a, b, limits);
  BestTiming best;
  for (double share : kAccelerationShares)
    timeStretch(p, limits, margin, dt, share * pathAcceleration(limits, margin), best);
  if (!std::isfinite(best.duration)) return false;
  out = std::move(best.trajectory);
  tags = std::move(best.tags);
  return true;
}

// `piece` after `out` (which ends at rest where the piece starts), with its corners.
void append(JointTrajectory& out, JointTrajectory&& piece, std::vector<int>* corner,
            const std::vector<int>& tags) {
  const bool first = out.points.empty();
  const double offset = first ? 0.0 : out.points.back().time_from_start;
  for (size_t p = first ? 0 : 1; p < piece.points.size(); ++p) {
    piece.points[p].time_from_start += offset;
    out.points.push_back(std::move(piece.points[p]));
    if (corner) corner->push_back(tags.empty() ? -1 : tags[p]);
  }
}

// The cosine of the angle between the segments before and after inner waypoint k (1: straight
// on, -1: back the way it came).
double turn(const Path& w, size_t k) {
  const std::vector<double> in = direction(w, k - 1), out = direction(w, k);
  double c = 0;
  for (size_t j = 0; j < in.size(); ++j) c += in[j] * out[j];
  return c;
}

// The inner waypoints no blend can pass: a corner that turns back, or a segment of no length.
void markUnblendable(const Path& w, std::vector<bool>& stopAt) {
  stopAt.resize(w.size(), false);
  if (w.empty()) return;
  stopAt.front() = stopAt.back() = true;
  for (size_t k = 1; k + 1 < w.size(); ++k)
    if (length(w[k - 1], w[k]) < 1e-9 || length(w[k], w[k + 1]) < 1e-9 || turn(w, k) < kTurnsBack)
      stopAt[k] = true;
}

// The sharpest corner strictly between a and b.
size_t sharpestCorner(const Path& w, size_t a, size_t b) {
  size_t sharpest = a + 1;
  for (size_t k = a + 2; k < b; ++k)
    if (turn(w, k) < turn(w, sharpest)) sharpest = k;
  return sharpest;
}

}  // namespace

JointTrajectory timeBlendedPath(const Path& waypoints, std::vector<bool>& stopAt,
                                const JointLimits& limits, double limitMargin, double dt,
                                std::vector<int>* corner, double* stoppingDuration) {
  JointTrajectory out;
  if (corner) corner->clear();
  if (stoppingDuration) *stoppingDuration = 0;
  markUnblendable(waypoints, stopAt);
  if (waypoints.size() < 2) {
    if (!waypoints.empty()) {
      out.points.push_back({waypoints[0], std::vector<double>(waypoints[0].size(), 0.0), 0.0});
      if (corner) corner->push_back(-1);
    }
    return out;
  }
  std::vector<int> tags;
  for (size_t a = 0; a + 1 < waypoints.size();) {
    size_t b = a + 1;
    while (!stopAt[b]) ++b;
    JointTrajectory stopping =
        timeJointPath(Path(waypoints.begin() + static_cast<std::ptrdiff_t>(a),
                           waypoints.begin() + static_cast<std::ptrdiff_t>(b) + 1),
                      limits, limitMargin, dt);
    JointTrajectory blended;
    const bool faster = b > a + 1 &&
                        blendStretch(waypoints, a, b, limits, limitMargin, dt, blended, tags) &&
                        blended.duration() < stopping.duration();
    if (!faster && b > a + 2) {
      // One sharp corner can make the uniform timing of the whole stretch slow: a stop there
      // first, the two stretches on either side timed again.
      stopAt[sharpestCorner(waypoints, a, b)] = true;
      continue;
    }
    if (stoppingDuration) *stoppingDuration += stopping.duration();
    if (faster) {
      append(out, std::move(blended), corner, tags);
    } else {
      for (size_t k = a + 1; k < b; ++k) stopAt[k] = true;
      append(out, std::move(stopping), corner, {});
    }
    a = b;
  }
  return out;
}

Status timeJointPathAround(const ArmKinematicsInterface& k, CollisionInterface& c,
                           const Path& waypoints, double dt, JointTrajectory& out,
                           BlendReport& report, const Logger* log) {
  report = {};
  if (waypoints.empty()) return Status::Failure("no waypoints to time");
  for (size_t i = 0; i < waypoints.size(); ++i)
    if (Status bad = checkJointLimits(k.limits(), waypoints[i],
                                      ("waypoint " + std::to_string(i + 1)).c_str());
        !bad)
      return bad;
  std::vector<bool> stopAt;
  std::vector<int> corner;
  for (;;) {
    JointTrajectory t = timeBlendedPath(waypoints, stopAt, k.limits(), k.limitMargin(), dt, &corner,
                                        &report.stoppingDuration_s);
    t.joint_names = k.jointNames();
    ++report.checks;
    const TrajectoryCollisionResult r = c.checkTrajectory(t);
    // The collision lies between point `waypoint` (1-based) and the next: its blend, if any.
    const int at = r.clear() || r.waypoint == 0 ? -1 : corner[r.waypoint - 1];
    if (!r.clear() && at > 0 && !stopAt[static_cast<size_t>(at)]) {
      stopAt[static_cast<size_t>(at)] = true;
      ++report.collidingBlends;
      continue;
    }
    // Not a blend's doing: the check of the driver names it.
    if (!r.clear()) return collisionRefusal(k, c, t, nullptr, log);
    if (r.startInCollision && log && *log) (*log)->warn("{}: allowed, the way out", c.describe(r));
    for (size_t i = 1; i + 1 < waypoints.size(); ++i)
      if (stopAt[i]) report.stops.push_back(i);
    report.duration_s = t.duration();
    out = std::move(t);
    return Status::Ok();
  }
}

}  // namespace star::planning
