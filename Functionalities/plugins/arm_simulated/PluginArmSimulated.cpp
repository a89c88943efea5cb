// PluginArmSimulated: an arm whose drives take position, velocity and acceleration setpoints and
// interpolate between them (a quintic from the reference's state to each setpoint's, as servo
// drives fed a setpoint stream with feed-forward do: continuous in acceleration), each joint
// tracking that reference within its velocity and acceleration limits, on the framework's clock (so
// it runs as fast as a simulated clock goes). It refuses setpoints outside the joint limits. Fault
// injection for tests: refuse setpoints after N, stop answering after N reads, freeze (hold still,
// ignoring setpoints) after N setpoints, report one joint too few after N reads. It counts what it
// received (ArmProbe), so that tests see the driver's effect on the arm.
#include <algorithm>
#include <cmath>
#include <mutex>
#include <random>
#include <sstream>
#include <string>

#include "star/ArmInterface.hpp"
#include "star/Plugin.hpp"
#include "star/probes/ArmProbe.hpp"
#include "star/trajectory/Sampling.hpp"

namespace star {

namespace {

// A fault injected for the tests once this many calls of one kind were made (-1: never).
class FaultAfter {
 public:
  FaultAfter(const char* name, const char* calls, const std::string& what)
      : property_(name, -1, calls, "fault injection: " + what + " (-1: never)",
                  valid::inRange(-1, 1 << 30)) {}
  VProperty<int>& property() { return property_; }
  int count() const { return property_(); }
  bool due(uint64_t made) const { return property_() >= 0 && made >= uint64_t(property_()); }

 private:
  VProperty<int> property_;
};

}  // namespace

class PluginArmSimulated final : public ArmInterface, public ArmProbe {
 public:
  PluginArmSimulated() {
    registerProperty(initial_, noise_);
    registerProperty(refuseAfter_.property());
    registerProperty(silentAfter_.property());
    registerProperty(gain_);
    registerProperty(freezeAfter_.property());
    registerProperty(fewerJointsAfter_.property());
  }

  ArmResult connect(const ArmDescription& arm) override {
    const size_t n = arm.jointNames.size();
    if (JointLimitCheck c = checkJointLimits(arm.limits, initial_()); !c.ok())
      return ArmResult::failure(ArmResult::Code::Refused,
                                "InitialJointPositions: " + describe(c, arm.limits));
    arm_ = arm;
    q_ = initial_();
    v_.assign(n, 0.0);
    target_ = fromPos_ = q_;
    for (auto* v : {&targetVelocity_, &targetAcceleration_, &fromVel_, &fromAcc_})
      v->assign(n, 0.0);
    last_ = lastSetpoint_ = due_ = from_ = clock().now();
    connected_ = true;
    status_ = ArmStatusCode::Ready;
    if (logger()) logger()->info("simulated arm connected, {} joints", n);
    return ArmResult::success();
  }

  void disconnect() override {
    if (!connected_) return;
    brake();  // not a stop call of the driver's: ArmProbe does not count it
    connected_ = false;
    status_ = ArmStatusCode::Disconnected;
    if (logger()) logger()->info("simulated arm disconnected");
  }

  void cleanupHook() override { disconnect(); }

  // The drives follow setpoints: a trajectory needs nothing before its first one.
  ArmResult startTrajectory(const manipulation_msgs::JointTrajectory& /*checked*/) override {
    if (!connected_) return notConnected();
    count([](ArmCallCounts& c) { ++c.trajectories; });
    return ArmResult::success();
  }

  ArmResult readJointState(manipulation_msgs::JointState& state) override {
    const ArmResult r = measure(state);
    if (r.ok()) injectReadFaults(state);
    return r;
  }

  ArmResult sendJointSetpoint(const std::vector<double>& positions,
                              const std::vector<double>& velocities,
                              const std::vector<double>& accelerations) override {
    count([](ArmCallCounts& c) { ++c.setpointsSinceStop; });
    const ArmResult r = frozen() ? follow(frozenAt_, std::vector<double>(frozenAt_.size(), 0.0),
                                          std::vector<double>(frozenAt_.size(), 0.0))
                                 : follow(positions, velocities, accelerations);
    count([&r](ArmCallCounts& c) { ++(r.ok() ? c.setpoints : c.refusedSetpoints); });
    return r;
  }

  ArmCallCounts callCounts() const override {
    std::lock_guard<std::mutex> lock(countsMutex_);
    return counts_;
  }

 private:
  ArmResult measure(manipulation_msgs::JointState& state) {
    if (!connected_) return notConnected();
    if (silentAfter_.due(uint64_t(reads_)))
      return ArmResult::failure(ArmResult::Code::Timeout,
                                "simulated arm stopped answering (fault injection after " +
                                    std::to_string(silentAfter_.count()) + " reads)");
    ++reads_;
    advanceTo(clock().now());
    state.stamp = toSeconds(last_);
    state.names = arm_.jointNames;
    state.positions = q_;
    state.velocities = v_;
    if (noise_() > 0)
      for (double& q : state.positions) q += noiseDist_(rng_) * noise_();
    return ArmResult::success();
  }

  ArmResult follow(const std::vector<double>& positions, const std::vector<double>& velocities,
                   const std::vector<double>& accelerations) {
    if (!connected_) return notConnected();
    if (refuseAfter_.due(uint64_t(setpoints_)))
      return ArmResult::failure(ArmResult::Code::Refused,
                                "simulated arm refused the setpoint (fault injection after " +
                                    std::to_string(refuseAfter_.count()) + " setpoints)");
    if (JointLimitCheck c = checkJointLimits(arm_.limits, positions); !c.ok())
      return ArmResult::failure(ArmResult::Code::InvalidSetpoint,
                                "setpoint " + describe(c, arm_.limits));
    if (JointLimitCheck c = checkJointValues(velocities, q_.size()); !c.ok())
      return ArmResult::failure(ArmResult::Code::InvalidSetpoint,
                                "setpoint velocities: " + describe(c));
    if (JointLimitCheck c = checkJointValues(accelerations, q_.size()); !c.ok())
      return ArmResult::failure(ArmResult::Code::InvalidSetpoint,
                                "setpoint accelerations: " + describe(c));
    ++setpoints_;
    advanceTo(clock().now());
    command(positions, velocities, accelerations);
    status_ = ArmStatusCode::Moving;
    return ArmResult::success();
  }

 public:
  ArmResult stop() override {
    count([](ArmCallCounts& c) {
      ++c.stops;
      c.setpointsSinceStop = 0;
    });
    if (!connected_) return notConnected();
    brake();
    return ArmResult::success();
  }

  ArmStatusCode status() const override { return status_; }

 private:
  // As a drive's quick stop does: every joint decelerates at a constant rate to rest, all
  // within the same time, which the joint with the longest stop sets (so none is above its
  // acceleration limit). The reference from (q, v) to (q + v T / 2, 0) over T, decelerating at
  // v / T throughout, is then a linear velocity ramp from the arm's own state: it does not
  // overshoot or come back.
  void brake() {
    advanceTo(clock().now());
    double stopTime = 1e-3;
    for (size_t j = 0; j < q_.size(); ++j)
      stopTime = std::max(stopTime, std::fabs(v_[j]) / arm_.limits.maxAcceleration[j]);
    for (size_t j = 0; j < q_.size(); ++j) {
      target_[j] =
          std::clamp(q_[j] + 0.5 * v_[j] * stopTime, arm_.limits.lower[j], arm_.limits.upper[j]);
      fromPos_[j] = q_[j];
      fromVel_[j] = v_[j];
      fromAcc_[j] = targetAcceleration_[j] = -v_[j] / stopTime;
      targetVelocity_[j] = 0.0;
    }
    from_ = last_;
    due_ = last_ + fromSeconds(stopTime);
    status_ = ArmStatusCode::Stopped;
  }

  // Fault injection on a state just read, and its count.
  void injectReadFaults(manipulation_msgs::JointState& state) {
    uint64_t before = 0;
    count([&before](ArmCallCounts& c) { before = c.reads++; });
    if (fewerJointsAfter_.due(before) && !state.positions.empty()) {
      state.positions.pop_back();
      state.velocities.pop_back();
    }
  }
  // After FreezeAfter accepted setpoints the arm holds where it was then, whatever it is sent.
  bool frozen() {
    if (!freezeAfter_.due(callCounts().setpoints)) return false;
    if (frozenAt_.empty()) frozenAt_ = q_;
    return true;
  }

  ArmResult notConnected() const {
    return ArmResult::failure(ArmResult::Code::NotConnected, "simulated arm is not connected");
  }

  // The reference of each joint: a quintic from where the reference was when the setpoint came
  // (position, velocity, acceleration) to the setpoint, due one setpoint interval later. Past
  // its end it goes on at the setpoint's velocity for one more interval (a drive bridging one
  // missing setpoint), then holds still.
  trajectory::JointSample reference(size_t j, Time t) const {
    const double span = toSeconds(due_ - from_);
    const double s = span > 0 ? toSeconds(t - from_) / span : 1.0;
    const double p1 = target_[j], v1 = targetVelocity_[j];
    if (s >= 1.0) {
      const double past = std::min(toSeconds(t - due_), span);
      return {p1 + v1 * past, toSeconds(t - due_) < span ? v1 : 0.0, 0.0};
    }
    return trajectory::quinticHermite(fromPos_[j], fromVel_[j], fromAcc_[j], p1, v1,
                                      targetAcceleration_[j], span, s);
  }

  // Integrates the joint model from the last update to `now` in steps of at most 1 ms: each
  // joint's velocity follows the reference's velocity plus TrackingGain times the position
  // error, with acceleration and velocity limited throughout (a lag, where the reference asks
  // for more than the limits, stays a lag).
  void advanceTo(Time now) {
    constexpr double kStep = 0.001;
    double remaining = toSeconds(now - last_);
    Time t = last_;
    last_ = now;
    while (remaining > 1e-12) {
      const double dt = std::min(kStep, remaining);
      remaining -= dt;
      t += fromSeconds(dt);
      for (size_t j = 0; j < q_.size(); ++j) {
        const double amax = arm_.limits.maxAcceleration[j], vmax = arm_.limits.maxVelocity[j];
        const trajectory::JointSample ref = reference(j, t);
        const double wanted = ref.velocity + gain_() * (ref.position - q_[j]);
        const double a = std::clamp((wanted - v_[j]) / dt, -amax, amax);
        const double v = std::clamp(v_[j] + a * dt, -vmax, vmax);
        q_[j] =
            std::clamp(q_[j] + 0.5 * (v_[j] + v) * dt, arm_.limits.lower[j], arm_.limits.upper[j]);
        v_[j] = v;
      }
    }
  }

  // A new setpoint: the reference goes on from where it is now (continuous in position, velocity
  // and acceleration, however early or late the setpoint comes) and reaches it one interval from
  // now.
  void command(const std::vector<double>& positions, const std::vector<double>& velocities,
               const std::vector<double>& accelerations) {
    // The stream's period, averaged: a setpoint that comes early or late (a loaded machine, a
    // network) moves one arrival, not the period the drive interpolates over.
    const double since = toSeconds(last_ - lastSetpoint_);
    if (since >= 0.0005 && since <= 0.2)
      interval_ += 0.2 * (since - interval_);  // else the first one, or after a pause
    const double interval = interval_;
    for (size_t j = 0; j < q_.size(); ++j) {
      const trajectory::JointSample now = reference(j, last_);
      fromPos_[j] = now.position;
      fromVel_[j] = now.velocity;
      fromAcc_[j] = now.acceleration;
    }
    lastSetpoint_ = from_ = last_;
    due_ = last_ + fromSeconds(interval);
    target_ = positions;
    targetVelocity_ = velocities;
    targetAcceleration_ = accelerations;
  }

  VProperty<std::vector<double>> initial_{
      "InitialJointPositions",
      {0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0},
      "rad",
      "where the arm starts; the default is the ready pose: tool pointing down, 0.395 m in "
      "front of the base at 0.214 m height, away from singularities and limits"};
  VProperty<double> noise_{"PositionNoise", 0.0, "rad",
                           "standard deviation of the noise on measured positions",
                           valid::inRange(0.0, 0.01)};
  FaultAfter refuseAfter_{"RefuseSetpointsAfter", "setpoints",
                          "refuse every setpoint after this many"};
  VProperty<double> gain_{"TrackingGain", 20.0, "1/s",
                          "proportional gain of the joint servo on the position error",
                          valid::inRange(0.1, 200.0)};
  FaultAfter silentAfter_{"StopAnsweringAfter", "reads", "time out every read after this many"};

  FaultAfter freezeAfter_{"FreezeAfter", "setpoints",
                          "after this many setpoints the arm brakes and holds still, accepting "
                          "but ignoring every further one"};
  FaultAfter fewerJointsAfter_{"ReportFewerJointsAfter", "reads",
                               "after this many reads every state misses its last joint"};

  // What the arm received (ArmProbe), under a lock: a test reads it from its own thread, and sees
  // the counts of one moment.
  template <class Change>
  void count(Change change) {
    std::lock_guard<std::mutex> lock(countsMutex_);
    change(counts_);
  }
  mutable std::mutex countsMutex_;
  ArmCallCounts counts_;
  std::vector<double> frozenAt_;

  ArmDescription arm_;
  std::vector<double> q_, v_, target_, targetVelocity_, targetAcceleration_, fromPos_, fromVel_,
      fromAcc_;
  Time last_{0}, lastSetpoint_{0}, due_{0}, from_{0};
  double interval_ = 0.01;  // s, the setpoint stream's period as measured
  bool connected_ = false;
  ArmStatusCode status_ = ArmStatusCode::Disconnected;
  int reads_ = 0, setpoints_ = 0;
  std::mt19937 rng_{42};
  std::normal_distribution<double> noiseDist_{0.0, 1.0};
};

}  // namespace star

STAR_EXPORT_PLUGIN(star::PluginArmSimulated, star::ArmInterface)
