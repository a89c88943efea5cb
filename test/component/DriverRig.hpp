#pragma once
// ArmDriver deployed as a user would (its library, its cfg, --set overrides) on a simulated
// clock, with the test holding time and talking to it over the in-process topics.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <optional>

#include "star/Deployment.hpp"
#include "star/manipulation_msgs/ArmStatus.hpp"
#include "star/manipulation_msgs/JointState.hpp"
#include "star/manipulation_msgs/ToolMotionCommand.hpp"

namespace startest {

using star::manipulation_msgs::ArmStatus;
using star::manipulation_msgs::JointState;
using star::manipulation_msgs::ToolMotionCommand;

struct DriverRig {
  star::SimulatedClock clock;
  star::SimulatedClock::Participant holder{clock};
  star::Runtime runtime{clock, star::PluginLoader({STAR_BUILD_LIB_DIR})};
  std::shared_ptr<star::StarComponent> driver;
  star::VPublisher<ToolMotionCommand> commandOut{"test_command"};
  star::VPublisher<JointState> jointStateOut{"test_joint_state"};
  // Deep enough for what one step publishes; small enough that the soak test touches every
  // slot while warming up.
  star::VSubscriber<ArmStatus> statusIn{"test_status", star::Semantics::queue(256)};
  star::VSubscriber<JointState> setpointsIn{"test_setpoints", star::Semantics::queue(1024)};
  star::VSubscriber<JointState> jointStateIn{"test_joint_state_in", star::Semantics::latest()};
  std::vector<ArmStatus> statuses;
  std::vector<JointState> setpoints;
  uint64_t nextId = 0;

  star::Status configure(const std::vector<std::string>& sets = {},
                         const std::string& cfgFile = "ArmDriver.xml") {
    return configureWith(star::parseComponentConfig(STAR_SOURCE_DIR "/cfg/" + cfgFile), sets);
  }

  // ArmDriver as a shipped deployment file configures it: its cfg with the deployment's layer.
  star::Status configureFromDeployment(const std::string& deploymentFile,
                                       const std::vector<std::string>& sets = {}) {
    auto spec = star::parseDeployment(STAR_SOURCE_DIR "/cfg/deployments/" + deploymentFile);
    if (!spec) return spec.status();
    for (const auto& e : spec->components)
      if (e.name == "ArmDriver") return configureWith(star::componentConfig(spec.value(), e), sets);
    return star::Status::Failure(deploymentFile + " deploys no ArmDriver");
  }

  star::Status configureWith(const star::Expected<star::ComponentConfig>& cfg,
                             const std::vector<std::string>& sets) {
    if (!cfg) return cfg.status();
    auto made = runtime.plugins().create<star::StarComponent>("arm_driver");
    if (!made) return made.status();
    driver = made.value();
    driver->setName("ArmDriver");
    std::vector<star::Override> overrides;
    for (const auto& s : sets) {
      auto o = star::parseOverride(s);
      if (!o) return o.status();
      overrides.push_back(o.value());
    }
    if (star::Status s = driver->configure(cfg.value(), overrides, runtime); !s) return s;
    commandOut.bind("tool_command", "inprocess");
    jointStateOut.bind("joint_state", "inprocess");
    statusIn.bind("arm_status", "inprocess");
    setpointsIn.bind("joint_command", "inprocess");
    jointStateIn.bind("joint_state", "inprocess");
    for (star::PortBase* p : std::initializer_list<star::PortBase*>{
             &commandOut, &jointStateOut, &statusIn, &setpointsIn, &jointStateIn}) {
      p->setPath("test." + p->name());
      if (star::Status s = runtime.inProcess().connect(*p); !s) return s;
    }
    statusIn.setActive(true);
    setpointsIn.setActive(true);
    jointStateIn.setActive(true);
    return star::Status::Ok();
  }

  star::Status start() {
    star::Status s = driver->start();
    step(0.005);  // the first period: the driver reads the arm and says it is idle
    return s;
  }

  ~DriverRig() {
    if (driver) {
      driver->stop();
      for (star::PortBase* p : std::initializer_list<star::PortBase*>{
               &commandOut, &jointStateOut, &statusIn, &setpointsIn, &jointStateIn})
        runtime.inProcess().disconnect(*p);
      if (driver->state() == star::State::Error) driver->recover();  // cleanup needs it stopped
      driver->cleanup();
    }
  }

  // Lets simulated time run for `seconds`, collecting what the driver published.
  void step(double seconds) {
    holder.sleepFor(star::fromSeconds(seconds));
    drain();
  }
  void drain() {
    ArmStatus s;
    while (statusIn.read(s) == star::ReadResult::NewData) statuses.push_back(s);
    JointState j;
    while (setpointsIn.read(j) == star::ReadResult::NewData) setpoints.push_back(j);
  }

  uint64_t send(const star::Transform3D& target,
                ToolMotionCommand::Motion motion = ToolMotionCommand::Motion::Linear) {
    ToolMotionCommand c;
    c.id = ++nextId;
    c.target = target;
    c.motion = motion;
    commandOut.write(c);
    return c.id;
  }

  // Steps (at odd milliseconds, between the driver's periods) until the command is done or
  // failed, at most `timeout` simulated seconds; returns that status, if any.
  std::optional<ArmStatus> waitFor(uint64_t id, double timeout = 30) {
    for (double t = 0; t < timeout; t += 0.05) {
      step(0.05);
      for (const ArmStatus& s : statuses)
        if (s.command_id == id &&
            (s.state == ArmStatus::State::Done || s.state == ArmStatus::State::Error))
          return s;
    }
    return std::nullopt;
  }

  JointState jointState() {
    JointState j;
    jointStateIn.read(j);
    return j;
  }
};

}  // namespace startest
