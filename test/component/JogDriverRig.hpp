#pragma once
// A driver rig (DriverRig, or test/safety's SafetyRig) plus a jog sender on jog_command and
// every measured joint state (the recording's rows), and what the jog tests of both check with.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "CollisionFixture.hpp"
#include "DriverRig.hpp"
#include "KinematicsFixture.hpp"
#include "star/manipulation_msgs/JogCommand.hpp"

namespace startest {

template <class Rig>
struct WithJog : Rig {
  star::VPublisher<star::manipulation_msgs::JogCommand> jogOut{"test_jog"};
  star::VSubscriber<JointState> measuredIn{"test_measured", star::Semantics::queue(4096)};
  std::vector<JointState> measured;

  star::Status configure(const std::vector<std::string>& sets = {}) {
    if (star::Status s = Rig::configure(sets); !s) return s;
    jogOut.bind("jog_command", "inprocess");
    measuredIn.bind("joint_state", "inprocess");
    for (star::PortBase* p : std::initializer_list<star::PortBase*>{&jogOut, &measuredIn}) {
      p->setPath("test." + p->name());
      if (star::Status s = this->runtime.inProcess().connect(*p); !s) return s;
    }
    measuredIn.setActive(true);
    return star::Status::Ok();
  }
  ~WithJog() {
    this->runtime.inProcess().disconnect(jogOut);
    this->runtime.inProcess().disconnect(measuredIn);
  }
  // `seconds` of `command` sent every 20 ms (50 Hz), as a held button does.
  void hold(const star::manipulation_msgs::JogCommand& command, double seconds) {
    for (double t = 0; t < seconds; t += 0.02) {
      jogOut.write(command);
      step(0.02);
    }
  }
  void step(double seconds) {
    Rig::step(seconds);
    JointState j;
    while (measuredIn.read(j) == star::ReadResult::NewData) measured.push_back(j);
  }
  std::string lastReason() const {
    return this->statuses.empty() ? "" : this->statuses.back().reason;
  }
  bool said(const std::string& text) const {
    for (const ArmStatus& s : this->statuses)
      if (s.reason.find(text) != std::string::npos) return true;
    return false;
  }
};

// The KDL kinematics as the driver's cfg loads it: the limits, the tool's height.
inline LoadedKinematics& jogKinematics() {
  static auto kin = loadKinematics(kKdlPlugin);
  return kin;
}
inline const star::JointLimits& jogLimits() { return jogKinematics().k->limits(); }
inline double jogToolZ(const std::vector<double>& q) {
  star::Transform3D t;
  jogKinematics().k->computeDirectKinematics(q, t);
  return t.position()[2];
}

// Every measured row within the joint limits, velocity and jerk limits (third differences of
// the positions, one per period), as a plot of the recording would show.
inline void expectWithinLimits(const std::vector<JointState>& rows, const star::JointLimits& l) {
  const double dt = 0.01;
  for (size_t k = 3; k < rows.size(); ++k)
    for (size_t j = 0; j < 6; ++j) {
      const auto q = [&](size_t i) { return rows[i].positions[j]; };
      ASSERT_TRUE(l.contains(j, q(k))) << "row " << k << " joint " << j + 1;
      ASSERT_LE(std::fabs(q(k) - q(k - 1)) / dt, l.maxVelocity[j] * 1.001) << "row " << k;
      const double jerk = std::fabs(q(k) - 3 * q(k - 1) + 3 * q(k - 2) - q(k - 3)) / (dt * dt * dt);
      ASSERT_LE(jerk, l.maxJerk[j] * 1.05) << "row " << k << " joint " << j + 1;
    }
}

// The first setpoint from which on the driver asks for no motion (at rest, and every later one
// the same), or -1.
inline int restingFrom(const std::vector<JointState>& setpoints) {
  for (size_t k = 0; k < setpoints.size(); ++k) {
    bool rest = true;
    for (size_t i = k; i < setpoints.size() && rest; ++i)
      for (size_t j = 0; j < 6; ++j)
        rest = rest && setpoints[i].velocities[j] == 0 &&
               setpoints[i].positions[j] == setpoints[k].positions[j];
    if (rest) return static_cast<int>(k);
  }
  return -1;
}

}  // namespace startest
