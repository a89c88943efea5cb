#pragma once
// A JogController on the real KDL kinematics and FCL collision plugins (their shipped cfg), and
// a run of it that records every setpoint, as the driver would send them.
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "CollisionFixture.hpp"
#include "KinematicsFixture.hpp"
#include "star/jogging/JogController.hpp"

namespace startest {

struct JogRecord {
  star::jogging::JogStep step;
  std::vector<double> q, qd, qdd;
  double clearance = 0;  // as the controller saw it at q
};

class JogRig {
 public:
  explicit JogRig(bool withCollision = true, star::jogging::JogSettings s = {}) : settings(s) {
    kin_ = loadKinematics(kKdlPlugin);
    if (withCollision) col_ = loadCollision();
  }
  // Configured and started at q; false (with the reason in `status`) when anything failed.
  bool start(const std::vector<double>& q) {
    if (!kin_.status) return fail(kin_.status);
    if (!col_.status) return fail(col_.status);
    status = controller.configure(settings, kin_.k->limits(), *kin_.k, col_.c.get());
    if (status) status = controller.start(q);
    return status.ok();
  }
  // `steps` periods of the command `command(k)` (nullptr: none) received `age(k)` ago.
  void run(
      int steps, const std::function<const star::manipulation_msgs::JogCommand*(int)>& command,
      const std::function<double(int)>& age = [](int) { return 0.0; }) {
    for (int k = 0; k < steps; ++k) {
      JogRecord r;
      r.step = controller.step(command(k), age(k));
      r.q = controller.setpoint().q;
      r.qd = controller.setpoint().qd;
      r.qdd = controller.setpoint().qdd;
      r.clearance = r.step.clearance;
      records.push_back(std::move(r));
    }
  }
  star::ArmKinematicsInterface& kinematics() { return *kin_.k; }
  star::CollisionInterface* collision() { return col_.c.get(); }
  const star::JointLimits& limits() { return kin_.k->limits(); }

  star::jogging::JogSettings settings;
  star::jogging::JogController controller;
  std::vector<JogRecord> records;
  star::Status status = star::Status::Ok();

 private:
  bool fail(const star::Status& s) {
    status = s;
    return false;
  }
  LoadedKinematics kin_;
  LoadedCollision col_;
};

inline star::manipulation_msgs::JogCommand twist(star::manipulation_msgs::JogCommand::Frame f,
                                                 std::array<double, 6> t, double speed = 1) {
  return star::manipulation_msgs::JogCommand::ofTwist(f, t, speed);
}

inline star::manipulation_msgs::JogCommand jointJog(std::vector<double> v, double speed = 1) {
  return star::manipulation_msgs::JogCommand::ofJoints(std::move(v), speed);
}

// Every recorded setpoint (and the start, `q0` at rest) within the joint limits, velocities,
// accelerations and the jerk between two setpoints within the arm's limits (which the
// controller uses with the margin: a little overshoot still passes these).
inline void expectWithinLimits(const std::vector<JogRecord>& records, const std::vector<double>& q0,
                               const star::JointLimits& l, double period) {
  std::vector<double> lastA(q0.size(), 0.0), lastQ = q0;
  for (size_t k = 0; k < records.size(); ++k) {
    const JogRecord& r = records[k];
    for (size_t j = 0; j < q0.size(); ++j) {
      ASSERT_TRUE(l.contains(j, r.q[j])) << "step " << k << " joint " << j + 1 << " = " << r.q[j];
      ASSERT_LE(std::fabs(r.qd[j]), l.maxVelocity[j]) << "step " << k << " joint " << j + 1;
      ASSERT_LE(std::fabs(r.q[j] - lastQ[j]), l.maxVelocity[j] * period) << "step " << k;
      ASSERT_LE(std::fabs(r.qdd[j]), l.maxAcceleration[j] * (1 + 1e-9)) << "step " << k;
      ASSERT_LE(std::fabs(r.qdd[j] - lastA[j]) / period, l.maxJerk[j] * (1 + 1e-9))
          << "step " << k << " joint " << j + 1;
    }
    lastA = r.qdd;
    lastQ = r.q;
  }
}

}  // namespace startest
