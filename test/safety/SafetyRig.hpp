#pragma once
// DriverRig (test/component) plus what the safety tests need: hand-made trajectories published
// on joint_trajectory, what ToolControlActivity published there, and the counts of what the
// simulated arm itself received (ArmProbe).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "DriverRig.hpp"
#include "star/Config.hpp"
#include "star/JointLimits.hpp"
#include "star/manipulation_msgs/JointTrajectory.hpp"
#include "star/probes/ArmProbe.hpp"
#include "star/trajectory/JerkLimitedProfile.hpp"

namespace startest {

using star::ArmCallCounts;
using star::manipulation_msgs::JointTrajectory;
using star::manipulation_msgs::JointTrajectoryPoint;

// The P-Rob 3's limits as urdf/prob3.urdf and the kinematics cfg give them.
constexpr double kMaxVelocity1 = 1.74533;  // rad/s, joint 1
// Joint 6's limits (cfg/plugins/arm_prob3_kinematics.xml): rad/s, rad/s^2, rad/s^3.
constexpr double kMaxVelocity6 = 2.79253, kMaxAcceleration6 = 6.98132, kMaxJerk6 = 69.8132;
// All six joints' velocity, acceleration and jerk limits (the positions' are not needed here).
inline star::JointLimits prob3Limits() {
  star::JointLimits l;
  l.maxVelocity = {1.74533, 1.74533, 2.44346, 2.79253, 2.79253, 2.79253};
  l.maxAcceleration = {2.61799, 2.61799, 4.36332, 3.49066, 3.49066, 6.98132};
  l.maxJerk = {26.1799, 26.1799, 43.6332, 34.9066, 34.9066, 69.8132};
  return l;
}

struct SafetyRig : DriverRig {
  star::VPublisher<JointTrajectory> trajectoryOut{"test_trajectory"};
  star::VSubscriber<JointTrajectory> plannedIn{"test_planned", star::Semantics::queue(64)};
  std::vector<JointTrajectory> planned;  // what ToolControlActivity published
  uint64_t nextTrajectoryId = 1000;

  star::Status configure(const std::vector<std::string>& sets = {}) {
    if (star::Status s = DriverRig::configure(sets); !s) return s;
    trajectoryOut.bind("joint_trajectory", "inprocess");
    plannedIn.bind("joint_trajectory", "inprocess");
    for (star::PortBase* p : std::initializer_list<star::PortBase*>{&trajectoryOut, &plannedIn}) {
      p->setPath("safety." + p->name());
      if (star::Status s = runtime.inProcess().connect(*p); !s) return s;
    }
    plannedIn.setActive(true);
    return star::Status::Ok();
  }
  ~SafetyRig() {
    if (!driver) return;
    driver->stop();
    for (star::PortBase* p : std::initializer_list<star::PortBase*>{&trajectoryOut, &plannedIn})
      runtime.inProcess().disconnect(*p);
  }

  void step(double seconds) {
    DriverRig::step(seconds);
    JointTrajectory t;
    while (plannedIn.read(t) == star::ReadResult::NewData)
      if (t.command_id < 1000) planned.push_back(t);  // not the test's own
  }

  // The simulated arm behind the driver, as the driver's ArmInterface slot holds it.
  const star::ArmProbe* probe() const {
    for (star::VariantActivity* a : driver->activities())
      for (star::FunctionalitySlot* f : a->functionalities())
        if (f->name() == "ArmInterface") return dynamic_cast<const star::ArmProbe*>(f->base());
    return nullptr;
  }
  ArmCallCounts counts() const {
    const star::ArmProbe* p = probe();
    EXPECT_NE(p, nullptr) << "the ArmInterface is not the simulated arm";
    return p ? p->callCounts() : ArmCallCounts{};
  }

  uint64_t publish(JointTrajectory t) {
    t.command_id = ++nextTrajectoryId;
    if (t.joint_names.empty()) t.joint_names = jointState().names;
    trajectoryOut.write(t);
    return t.command_id;
  }

  // Steps until the command has a status in `states` (Done or Error by default).
  std::optional<ArmStatus> waitForStatus(uint64_t id, double timeout = 30) {
    for (double t = 0; t < timeout; t += 0.05) {
      for (const ArmStatus& s : statuses)
        if (s.command_id == id &&
            (s.state == ArmStatus::State::Done || s.state == ArmStatus::State::Error))
          return s;
      step(0.05);
    }
    return std::nullopt;
  }
};

// A smooth move of one joint by `delta` rad in `duration` s, points every `dt` s, velocities the
// profile's derivative. The profile is the minimum-jerk quintic: at rest with zero acceleration
// at both ends, so that the driver's acceleration and jerk guards see a smooth motion (a peak
// acceleration of 5.77 delta / duration^2 and jerk of 60 delta / duration^3).
inline JointTrajectory smoothMove(const std::vector<double>& q0, size_t joint, double delta,
                                  double duration, double dt = 0.01) {
  JointTrajectory t;
  const size_t steps = static_cast<size_t>(std::ceil(duration / dt));
  for (size_t i = 0; i <= steps; ++i) {
    const double time = std::min(duration, static_cast<double>(i) * dt);
    const double s = time / duration, s2 = s * s, s3 = s2 * s;
    JointTrajectoryPoint p{q0, std::vector<double>(q0.size(), 0.0), time};
    p.positions[joint] += delta * s3 * (10 - 15 * s + 6 * s2);
    p.velocities[joint] = delta / duration * 30 * s2 * (1 - 2 * s + s2);
    t.points.push_back(std::move(p));
  }
  return t;
}

// Joint `joint` from q0 by `delta` (> 0) along the jerk-limited profile of `limits` (which may
// be beyond the arm's: the driver's guards are then what stops it), a point every dt and at
// each of the profile's jerk changes, so that the driver's cubic between two points is the
// profile itself and its setpoints have exactly the profile's velocity, acceleration and jerk.
inline JointTrajectory profileMove(const std::vector<double>& q0, size_t joint, double delta,
                                   const star::trajectory::AxisLimits& limits, double dt = 0.01) {
  star::trajectory::JerkLimitedProfile profile;
  const auto made = star::trajectory::JerkLimitedProfile::restToRest(delta, limits, profile);
  EXPECT_TRUE(made.ok()) << made.message;
  std::vector<double> times;
  for (double t = 0; t < profile.duration(); t += dt) times.push_back(t);
  double edge = 0;
  for (double d : profile.segmentDurations()) times.push_back(edge += d);
  std::sort(times.begin(), times.end());
  JointTrajectory out;
  for (double t : times) {
    if (!out.points.empty() && t - out.points.back().time_from_start < 1e-9) continue;
    const star::trajectory::AxisState a = profile.at(t);
    JointTrajectoryPoint p{q0, std::vector<double>(q0.size(), 0.0), t};
    p.positions[joint] += a.position;
    p.velocities[joint] = a.velocity;
    out.points.push_back(std::move(p));
  }
  return out;
}

// urdf/prob3.urdf with joint 1's upper limit at `upper` rad, written to a temporary file.
inline std::string urdfWithJoint1Upper(double upper) {
  std::ifstream in(STAR_SOURCE_DIR "/urdf/prob3.urdf");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "upper=\"2.95903\"";  // joint 1's, the first in the file
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "no " << from << " in prob3.urdf";
  if (at != std::string::npos)
    text.replace(at, from.size(), "upper=\"" + std::to_string(upper) + "\"");
  const std::string path =
      ::testing::TempDir() + "/prob3_joint1_upper_" + std::to_string(getpid()) + ".urdf";
  std::ofstream(path) << text;
  return path;
}

// The KDL plugin's shipped properties with another URDF, for a run-time swap.
inline star::FunctionalityEntry kinematicsWithUrdf(const std::string& urdf) {
  star::FunctionalityEntry e{"Kinematics", "arm_prob3_kinematics", {"safety test", 0}, {}};
  auto cfg =
      star::parseFunctionalityConfig(STAR_SOURCE_DIR "/cfg/plugins/arm_prob3_kinematics.xml");
  EXPECT_TRUE(cfg.ok()) << cfg.message();
  if (cfg) e.properties = cfg->properties;
  // Set whether or not the shipped file gives it (it leaves what is at its default out).
  star::upsertProperty(e.properties, star::PropertyEntry{"Urdf", urdf, e.source});
  return e;
}

}  // namespace startest
