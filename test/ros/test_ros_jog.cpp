// Jogging over ROS 1 (docs/jogging.md, "From ROS"): a rospy script in a process of its own
// (test/ros/publish_jog.py) publishes star_manipulation_msgs/JogCommand on /jog_command; the
// driver (prob3_ros_driver.xml, in star-deploy) moves myp-sim-node's arm while the jogs come and
// stops it by its deadman once they stop. Needs ROS_MASTER_URI, as every ros test.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <star_manipulation_msgs/ArmStatus.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include "ChildProcess.hpp"  // test/common
#include "star/ArmKinematicsInterface.hpp"
#include "star/Deployment.hpp"

namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

double wallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// What the test sees on the ROS graph: every /joint_state with its arrival (wall clock, as the
// publisher's stamps), and every /arm_status reason.
struct Watcher {
  struct Row {
    double t;
    std::vector<double> q;
  };
  std::mutex m;
  std::vector<Row> rows;
  std::vector<std::string> reasons;
  ros::Subscriber states, statuses;

  explicit Watcher(ros::NodeHandle& nh) {
    states = nh.subscribe<sensor_msgs::JointState>(
        "/joint_state", 100, [this](const sensor_msgs::JointState::ConstPtr& s) {
          std::lock_guard<std::mutex> l(m);
          if (s->position.size() == 6) rows.push_back({wallNow(), s->position});
        });
    statuses = nh.subscribe<star_manipulation_msgs::ArmStatus>(
        "/arm_status", 100, [this](const star_manipulation_msgs::ArmStatus::ConstPtr& s) {
          std::lock_guard<std::mutex> l(m);
          reasons.push_back(s->reason);
        });
  }
  std::vector<Row> copy() {
    std::lock_guard<std::mutex> l(m);
    return rows;
  }
};

double maxDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (size_t j = 0; j < a.size(); ++j) d = std::max(d, std::fabs(a[j] - b[j]));
  return d;
}

double toolZ(const std::vector<double>& q) {
  static star::RealtimeClock clock;
  static star::PluginLoader loader{{STAR_BUILD_LIB_DIR}};
  static std::shared_ptr<star::ArmKinematicsInterface> k = [] {
    auto made = loader.create<star::ArmKinematicsInterface>("arm_prob3_kinematics");
    if (!made) return std::shared_ptr<star::ArmKinematicsInterface>();
    made.value()->properties().find("Urdf")->setFromText(STAR_SOURCE_DIR "/urdf/prob3.urdf");
    if (!made.value()->configure({&clock, nullptr, "k"}))
      return std::shared_ptr<star::ArmKinematicsInterface>();
    return made.value();
  }();
  star::Transform3D t;
  if (!k || !k->computeDirectKinematics(q, t).ok()) return NAN;
  return t.position()[2];
}

TEST(RosJog, JogsFromARospyProcessMoveTheArmAndTheDeadmanStopsIt) {
  const std::string ns = "/star_jog_" + std::to_string(getpid());
  const std::string tmp = ::testing::TempDir();
  startest::ChildProcess node(
      {STAR_BIN_DIR "/myp-sim-node", "__name:=myp_sim" + ns.substr(1), "_namespace:=" + ns},
      tmp + "/myp_sim_jog.log");
  ASSERT_TRUE(node.waitForOutput("serving", 15s)) << node.output();
  startest::ChildProcess driver(
      {STAR_BIN_DIR "/star-deploy", STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_driver.xml",
       "--set", "ArmDriver.ArmInterface.Namespace=" + ns},
      tmp + "/star_deploy_jog.log");
  int argc = 0;
  if (!ros::isInitialized())
    ros::init(argc, nullptr, "star_ros_jog_test",
              ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  Watcher watch(nh);
  for (int i = 0; i < 1000 && watch.copy().empty(); ++i) std::this_thread::sleep_for(20ms);
  ASSERT_FALSE(watch.copy().empty()) << "no /joint_state from the driver:\n" << driver.output();
  const std::vector<double> q0 = watch.copy().back().q;

  // 0.1 m/s up in the base frame for a second, at 50 Hz, from a process of its own.
  startest::ChildProcess jogger(
      {"/usr/bin/python3", STAR_SOURCE_DIR "/test/ros/publish_jog.py",
       STAR_SOURCE_DIR "/Transports/ros/star_manipulation_msgs/msg/JogCommand.msg", "base", "1",
       "1.0", "50", "0", "0", "0.1", "0", "0", "0"},
      tmp + "/publish_jog.log");
  ASSERT_EQ(jogger.wait(30s), 0) << jogger.output() << driver.output();
  const std::string said = jogger.output();
  const size_t at = said.rfind("the last at ");
  ASSERT_NE(at, std::string::npos) << said;
  const double last = std::stod(said.substr(at + 12));
  std::this_thread::sleep_for(1500ms);  // the deadman, the stop and quiet after it

  const auto rows = watch.copy();
  ASSERT_GT(rows.size(), 100u);
  // Still moving in the last 0.1 s of the jogs: the arm went on as long as they came ...
  double movedLate = 0;
  const Watcher::Row* before = nullptr;
  for (const auto& r : rows) {
    if (r.t >= last - 0.15 && r.t <= last && before)
      movedLate = std::max(movedLate, maxDiff(r.q, before->q));
    before = &r;
  }
  EXPECT_GT(movedLate, 1e-4) << "not moving when the last jog went out";
  // ... and is at rest within the deadman (0.1 s), the stop from 0.1 m/s and the ROS hops
  // (publisher to driver, driver to node, node's state back): every row from last + 0.8 s on
  // is the final one.
  const std::vector<double>& qEnd = rows.back().q;
  for (const auto& r : rows) {
    if (r.t > last + 0.8) {
      ASSERT_LT(maxDiff(r.q, qEnd), 1e-5) << "still moving at last + " << r.t - last << " s";
    }
  }
  double restFrom = rows.back().t;  // the first row from which on every row is the final one
  for (auto r = rows.rbegin(); r != rows.rend() && maxDiff(r->q, qEnd) < 1e-5; ++r) restFrom = r->t;
  const double rise = toolZ(qEnd) - toolZ(q0);
  std::printf("at rest %.3f s after the last jog; the tool rose %.4f m\n", restFrom - last, rise);
  EXPECT_GT(rise, 0.05) << "the tool rose " << rise << " m";
  EXPECT_LT(rise, 0.12) << "the tool rose " << rise << " m";
  std::lock_guard<std::mutex> l(watch.m);
  bool deadman = false;
  for (const auto& s : watch.reasons) deadman = deadman || s.find("deadman") != std::string::npos;
  EXPECT_TRUE(deadman) << "no status named the deadman; the last: "
                       << (watch.reasons.empty() ? "(none)" : watch.reasons.back());
}

}  // namespace
