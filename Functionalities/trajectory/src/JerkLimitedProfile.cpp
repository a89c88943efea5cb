#include "star/trajectory/JerkLimitedProfile.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace star::trajectory {

const char* toString(ProfileStatus s) {
  switch (s) {
    case ProfileStatus::Ok:
      return "ok";
    case ProfileStatus::NotFinite:
      return "not finite";
    case ProfileStatus::LimitNotPositive:
      return "limit not positive";
    case ProfileStatus::NegativeDistance:
      return "negative distance";
    case ProfileStatus::AccelerationBeyondLimit:
      return "acceleration beyond its limit";
  }
  return "?";
}

namespace {

ProfileResult refuse(ProfileStatus status, const char* what, double value) {
  std::ostringstream os;
  os << what << " " << value << " is " << toString(status);
  return {status, os.str()};
}

ProfileResult checkLimits(const AxisLimits& l) {
  const std::pair<const char*, double> each[] = {{"velocity limit", l.velocity},
                                                 {"acceleration limit", l.acceleration},
                                                 {"jerk limit", l.jerk}};
  for (const auto& [name, value] : each) {
    if (!std::isfinite(value)) return refuse(ProfileStatus::NotFinite, name, value);
    if (!(value > 0)) return refuse(ProfileStatus::LimitNotPositive, name, value);
  }
  return {};
}

// The state after `t` s of constant jerk `j` from `s`.
AxisState advance(const AxisState& s, double j, double t) {
  return {s.position + t * (s.velocity + t * (s.acceleration / 2 + t * j / 6)),
          s.velocity + t * (s.acceleration + t * j / 2), s.acceleration + t * j, j};
}

// The acceleration half of a rest-to-rest profile that peaks at velocity v: the jerk ramps last
// tj each, the acceleration holds for hold between them. The limit a is reached only when
// v * jerk >= a^2; below that the ramps meet at a lower peak.
struct Ramp {
  double tj = 0, hold = 0;
  double duration() const { return 2 * tj + hold; }
};
Ramp rampTo(double v, double a, double j) {
  if (v * j >= a * a) return {a / j, v / a - a / j};
  return {std::sqrt(v / j), 0};
}

}  // namespace

ProfileResult JerkLimitedProfile::restToRest(double distance, const AxisLimits& limits,
                                             JerkLimitedProfile& out) {
  if (!std::isfinite(distance)) return refuse(ProfileStatus::NotFinite, "distance", distance);
  if (ProfileResult bad = checkLimits(limits); !bad.ok()) return bad;
  if (distance < 0) return refuse(ProfileStatus::NegativeDistance, "distance", distance);
  const double v = limits.velocity, a = limits.acceleration, j = limits.jerk;
  // The top speed is reached if accelerating to it and braking from it (each covering v * T / 2:
  // the velocity's S is symmetric about its middle) leaves room; else the peak velocity vp that
  // just covers the distance: d = vp * T(vp), with the acceleration limit reached (a quadratic in
  // vp) or, on shorter moves still, not (d = 2 j tj^3).
  Ramp ramp = rampTo(v, a, j);
  double peak = v;
  double cruise = (distance - v * ramp.duration()) / v;
  if (cruise < 0) {
    cruise = 0;
    const double tj = a / j;
    peak = a / 2 * (-tj + std::sqrt(tj * tj + 4 * distance / a));
    if (peak * j < a * a) {
      const double t = std::cbrt(distance / (2 * j));
      peak = j * t * t;
    }
    ramp = rampTo(peak, a, j);
  }
  JerkLimitedProfile p;
  p.build({ramp.tj, ramp.hold, ramp.tj, cruise, ramp.tj, ramp.hold, ramp.tj},
          {j, 0, -j, 0, -j, 0, j}, AxisState{});
  p.finish_ = AxisState{distance, 0, 0, 0};  // exact, whatever the rounding of the sums
  out = p;
  return {};
}

ProfileResult JerkLimitedProfile::stopFrom(double velocity, double acceleration,
                                           const AxisLimits& limits, JerkLimitedProfile& out) {
  if (!std::isfinite(velocity)) return refuse(ProfileStatus::NotFinite, "velocity", velocity);
  if (!std::isfinite(acceleration))
    return refuse(ProfileStatus::NotFinite, "acceleration", acceleration);
  if (ProfileResult bad = checkLimits(limits); !bad.ok()) return bad;
  const double a = limits.acceleration, j = limits.jerk;
  if (std::fabs(acceleration) > a * (1 + 1e-12)) {
    std::ostringstream os;
    os << "acceleration " << acceleration << " is beyond the acceleration limit " << a;
    return {ProfileStatus::AccelerationBeyondLimit, os.str()};
  }
  // Where the velocity would settle if the acceleration were ramped to zero at once: the side
  // of zero it lands on says which way to brake. Mirrored so that braking is negative: ramp the
  // acceleration to -peak, hold it, ramp it back to zero as the velocity reaches zero.
  const double settles = velocity + acceleration * std::fabs(acceleration) / (2 * j);
  const double m = settles >= 0 ? 1.0 : -1.0;
  const double v0 = m * velocity, a0 = m * std::clamp(acceleration, -a, a);
  double peak = a;
  double hold = (v0 + a0 * a0 / (2 * j) - a * a / j) / a;
  if (hold < 0) {
    hold = 0;
    peak = std::sqrt(std::max(0.0, j * v0 + a0 * a0 / 2));
  }
  JerkLimitedProfile p;
  p.build({(a0 + peak) / j, hold, peak / j, 0, 0, 0, 0}, {-m * j, 0, m * j, 0, 0, 0, 0},
          AxisState{0, velocity, acceleration, 0});
  p.finish_ = AxisState{p.starts_[7].position, 0, 0, 0};
  out = p;
  return {};
}

void JerkLimitedProfile::build(const std::array<double, 7>& durations,
                               const std::array<double, 7>& jerks, const AxisState& start) {
  durations_ = durations;
  jerks_ = jerks;
  starts_[0] = start;
  times_[0] = 0;
  for (size_t k = 0; k < 7; ++k) {
    durations_[k] = std::max(0.0, durations_[k]);  // a rounding below zero is no segment
    starts_[k + 1] = advance(starts_[k], jerks_[k], durations_[k]);
    times_[k + 1] = times_[k] + durations_[k];
  }
  end_ = times_[7];
  finish_ = starts_[7];
}

AxisState JerkLimitedProfile::at(double t) const {
  if (!(t < end_)) return finish_;
  if (!(t > 0))
    return AxisState{starts_[0].position, starts_[0].velocity, starts_[0].acceleration, jerks_[0]};
  size_t k = 0;
  while (k + 1 < 7 && times_[k + 1] <= t) ++k;
  return advance(starts_[k], jerks_[k], t - times_[k]);
}

double JerkLimitedProfile::timeAt(double s) const {
  double t = 0;
  timesAt(&s, 1, &t);
  return t;
}

void JerkLimitedProfile::timesAt(const double* s, size_t n, double* times) const {
  size_t k = 0;
  double guess = -1;  // the last answer's time in segment k; < 0: none yet
  for (size_t i = 0; i < n; ++i) {
    const double target = s[i];
    if (!(target > starts_[0].position)) {
      times[i] = 0;
      continue;
    }
    if (!(target < finish_.position)) {
      times[i] = end_;
      continue;
    }
    const size_t before = k;
    while (k + 1 < 7 && !(starts_[k + 1].position >= target)) ++k;
    if (k != before) guess = -1;
    // The position is a cubic in the segment's own time, increasing: Newton's steps from the
    // last answer (or the linear guess), kept inside the bracket by bisection where a step would
    // leave it.
    const AxisState& a = starts_[k];
    double lo = 0, hi = durations_[k];
    const double span = starts_[k + 1].position - a.position;
    double t = guess >= 0 ? guess : (span > 0 ? hi * (target - a.position) / span : 0);
    for (int it = 0; it < 60; ++it) {
      const AxisState at = advance(a, jerks_[k], t);
      const double err = at.position - target;
      if (err > 0)
        hi = t;
      else
        lo = t;
      if (std::fabs(err) <= 1e-15 * std::max(1.0, std::fabs(target)) || hi - lo <= 1e-15 * end_)
        break;
      const double next = at.velocity > 0 ? t - err / at.velocity : 0.5 * (lo + hi);
      t = next > lo && next < hi ? next : 0.5 * (lo + hi);
    }
    guess = t;
    times[i] = times_[k] + t;
  }
}

}  // namespace star::trajectory
