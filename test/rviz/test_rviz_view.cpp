// What RViz gets, over a real ROS master (ROS_MASTER_URI, started by scripts/test-all.sh on a
// free loopback port): the view deployment prob3_rviz_view.xml (TcpView alone) and Debian's
// robot_state_publisher in child processes, fed by this test as a driver in another process
// would feed them (joint_state, joint_trajectory, tool_command on ROS). Every pose is compared
// with the kinematics plugin's own FK.
#include <geometry_msgs/PoseStamped.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <star_manipulation_msgs/ToolMotionCommand.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/transform_listener.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <unistd.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "ChildProcess.hpp"  // test/common
#include "WaitUntil.hpp"
#include "star/ArmKinematicsInterface.hpp"
#include "star/Clock.hpp"
#include "star/Plugin.hpp"

namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

using startest::waitUntil;

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// The latest message of one topic, received on this test's spinner thread.
template <class M>
class Latest {
 public:
  explicit Latest(const std::string& topic) {
    ros::NodeHandle nh;
    sub_ = nh.subscribe<M>(topic, 10, [this](const typename M::ConstPtr& m) {
      std::lock_guard<std::mutex> l(mutex_);
      last_ = *m;
      ++count_;
    });
  }
  // Waits for a message that satisfies `ok` (the newest one is tested).
  template <class Ok>
  bool waitFor(Ok ok, std::chrono::milliseconds bound) {
    return waitUntil(
        [&] {
          std::lock_guard<std::mutex> l(mutex_);
          return count_ > 0 && ok(last_);
        },
        bound);
  }
  M last() {
    std::lock_guard<std::mutex> l(mutex_);
    return last_;
  }

 private:
  ros::Subscriber sub_;
  std::mutex mutex_;
  M last_;
  int count_ = 0;
};

double distance(const geometry_msgs::Point& p, const star::Transform3D& t) {
  return std::hypot(p.x - t.position()[0], p.y - t.position()[1], p.z - t.position()[2]);
}

// Angle between a ROS quaternion's rotation and t's (rad).
double angle(const geometry_msgs::Quaternion& q, const star::Transform3D& t) {
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  const star::Transform3D r({0, 0, 0},
                            {1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
                             2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                             2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)});
  return star::rotationDistance(r, t);
}

class RvizView : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    int argc = 0;
    ros::init(argc, nullptr, "star_rviz_test",
              ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
    ASSERT_TRUE(ros::master::check()) << "no ROS master at " << ros::master::getURI();
    spinner_ = std::make_unique<ros::AsyncSpinner>(1);
    spinner_->start();
    ros::param::del("/robot_description");  // so that the wait below sees the view's
    view_ = std::make_unique<startest::ChildProcess>(
        std::vector<std::string>{STAR_BIN_DIR "/star-deploy",
                                 STAR_SOURCE_DIR "/cfg/deployments/prob3_rviz_view.xml"},
        ::testing::TempDir() + "/rviz_view_" + std::to_string(getpid()) + ".log");
    ASSERT_TRUE(waitUntil([] { return ros::param::has("/robot_description"); }, 30s))
        << "the view never set robot_description; its log:\n"
        << view_->output();
    rsp_ = std::make_unique<startest::ChildProcess>(
        std::vector<std::string>{"/usr/lib/robot_state_publisher/robot_state_publisher",
                                 "__name:=star_rviz_test_rsp"},
        ::testing::TempDir() + "/rviz_rsp_" + std::to_string(getpid()) + ".log");
  }
  static void TearDownTestSuite() {
    rsp_.reset();
    view_.reset();
    spinner_.reset();
  }

  void SetUp() override {
    auto k = loader_.create<star::ArmKinematicsInterface>("arm_prob3_kinematics");
    ASSERT_TRUE(k) << k.message();
    kinematics_ = k.value();
    kinematics_->properties().find("Urdf")->setFromText(STAR_SOURCE_DIR "/urdf/prob3.urdf");
    ASSERT_TRUE(kinematics_->configure({&clock_, nullptr, "k"}));
    ros::NodeHandle nh;
    states_ = nh.advertise<sensor_msgs::JointState>("/joint_state", 10);
    ASSERT_TRUE(waitUntil([&] { return states_.getNumSubscribers() > 0; }, 20s))
        << "the view never subscribed to /joint_state";
  }
  void TearDown() override {
    if (kinematics_) kinematics_->cleanupHook();
  }

  star::Transform3D fk(const std::vector<double>& q) {
    star::Transform3D t;
    EXPECT_TRUE(kinematics_->computeDirectKinematics(q, t).ok());
    return t;
  }
  void publishState(const std::vector<double>& q) {
    sensor_msgs::JointState m;
    m.header.stamp = ros::Time::now();
    m.name = kinematics_->jointNames();
    m.position = q;
    m.velocity.assign(q.size(), 0.0);
    states_.publish(m);
  }
  // Random configurations inside the limits (fixed seed), and the ready pose.
  std::vector<std::vector<double>> configurations(int n) {
    std::mt19937 rng(18);
    std::vector<std::vector<double>> out = {{0, 0.3, 1.3, 0, 1.5415927, 0}};
    const star::JointLimits& l = kinematics_->limits();
    for (int i = 0; i < n; ++i) {
      std::vector<double> q(l.lower.size());
      for (size_t j = 0; j < q.size(); ++j)
        q[j] = std::uniform_real_distribution<double>(0.8 * l.lower[j], 0.8 * l.upper[j])(rng);
      out.push_back(q);
    }
    return out;
  }

  static std::unique_ptr<ros::AsyncSpinner> spinner_;
  static std::unique_ptr<startest::ChildProcess> view_, rsp_;
  star::RealtimeClock clock_;
  star::PluginLoader loader_{{STAR_BUILD_LIB_DIR}};
  std::shared_ptr<star::ArmKinematicsInterface> kinematics_;
  ros::Publisher states_;
};
std::unique_ptr<ros::AsyncSpinner> RvizView::spinner_;
std::unique_ptr<startest::ChildProcess> RvizView::view_, RvizView::rsp_;

TEST_F(RvizView, RobotDescriptionIsTheUrdf) {
  std::string urdf;
  ASSERT_TRUE(ros::param::get("/robot_description", urdf));
  EXPECT_EQ(urdf, readFile(STAR_SOURCE_DIR "/urdf/prob3.urdf"));
}

TEST_F(RvizView, TfOfRobotStatePublisherIsTheKinematicsFk) {
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  Latest<nav_msgs::Path> trace("/tcp_executed_path");
  for (const std::vector<double>& q : configurations(6)) {
    const star::Transform3D want = fk(q);
    const ros::Time sent = ros::Time::now();
    geometry_msgs::TransformStamped got;
    // Sent until robot_state_publisher's TF for it arrives (its first message may precede
    // the subscription, and it drops states that come faster than its publish_frequency).
    const bool arrived = waitUntil(
        [&] {
          publishState(q);
          std::this_thread::sleep_for(30ms);
          if (!buffer.canTransform("base_link", "tcp_link", ros::Time(0))) return false;
          got = buffer.lookupTransform("base_link", "tcp_link", ros::Time(0));
          return got.header.stamp >= sent;
        },
        20s);
    ASSERT_TRUE(arrived) << "no TF base_link -> tcp_link after " << sent << "; " << rsp_->output()
                         << view_->output();
    const auto& p = got.transform.translation;
    geometry_msgs::Point at;
    at.x = p.x, at.y = p.y, at.z = p.z;
    EXPECT_LT(distance(at, want), 1e-3)
        << "TF " << p.x << " " << p.y << " " << p.z << ", FK " << want.position()[0] << " "
        << want.position()[1] << " " << want.position()[2];
    EXPECT_LT(angle(got.transform.rotation, want), 1e-3);
    // The executed trace ends where the tool is.
    EXPECT_TRUE(trace.waitFor(
        [&](const nav_msgs::Path& m) {
          return !m.poses.empty() && distance(m.poses.back().pose.position, want) < 1e-6;
        },
        5s))
        << "the trace does not end at the FK of the last state";
    EXPECT_EQ(trace.last().header.frame_id, "base_link");
  }
}

TEST_F(RvizView, PlannedPathIsTheFkOfEveryTrajectoryPoint) {
  Latest<nav_msgs::Path> plan("/tcp_planned_path");
  ros::NodeHandle nh;
  auto pub = nh.advertise<trajectory_msgs::JointTrajectory>("/joint_trajectory", 4);
  ASSERT_TRUE(waitUntil([&] { return pub.getNumSubscribers() > 0; }, 20s));
  const auto qs = configurations(4);
  trajectory_msgs::JointTrajectory t;
  t.header.frame_id = "star:7:line";
  t.joint_names = kinematics_->jointNames();
  for (size_t i = 0; i < qs.size(); ++i) {
    trajectory_msgs::JointTrajectoryPoint p;
    p.positions = qs[i];
    p.time_from_start = ros::Duration(0.5 * double(i));
    t.points.push_back(p);
  }
  pub.publish(t);
  ASSERT_TRUE(
      plan.waitFor([&](const nav_msgs::Path& m) { return m.poses.size() == qs.size(); }, 10s))
      << view_->output();
  const nav_msgs::Path m = plan.last();
  EXPECT_EQ(m.header.frame_id, "base_link");
  for (size_t i = 0; i < qs.size(); ++i) {
    const star::Transform3D want = fk(qs[i]);
    EXPECT_LT(distance(m.poses[i].pose.position, want), 1e-9) << i;
    EXPECT_LT(angle(m.poses[i].pose.orientation, want), 1e-6) << i;
  }
  // A trajectory that names another joint is not drawn, and the view says why and goes on.
  t.joint_names[2] = "elbow";
  pub.publish(t);
  EXPECT_TRUE(view_->waitForOutput("no position for joint 'prob3_joint3'", 10s)) << view_->output();
  EXPECT_TRUE(view_->alive());
}

TEST_F(RvizView, GoalIsTheCommandsTarget) {
  Latest<geometry_msgs::PoseStamped> goal("/tcp_goal");
  ros::NodeHandle nh;
  auto pub = nh.advertise<star_manipulation_msgs::ToolMotionCommand>("/tool_command", 4);
  ASSERT_TRUE(waitUntil([&] { return pub.getNumSubscribers() > 0; }, 20s));
  const star::Transform3D target = fk({0.2, 0.4, 1.1, 0.1, 1.2, -0.3});
  star_manipulation_msgs::ToolMotionCommand c;
  c.id = 3;
  c.speed_scale = 1;
  c.target.position.x = target.position()[0];
  c.target.position.y = target.position()[1];
  c.target.position.z = target.position()[2];
  // The same quaternion path as the transport's: FK's rotation, sent through ROS and back.
  tf2::Matrix3x3 r(target.r(0, 0), target.r(0, 1), target.r(0, 2), target.r(1, 0), target.r(1, 1),
                   target.r(1, 2), target.r(2, 0), target.r(2, 1), target.r(2, 2));
  tf2::Quaternion q;
  r.getRotation(q);
  c.target.orientation.x = q.x(), c.target.orientation.y = q.y();
  c.target.orientation.z = q.z(), c.target.orientation.w = q.w();
  pub.publish(c);
  ASSERT_TRUE(goal.waitFor(
      [&](const geometry_msgs::PoseStamped& m) { return distance(m.pose.position, target) < 1e-9; },
      10s))
      << view_->output();
  EXPECT_EQ(goal.last().header.frame_id, "base_link");
  EXPECT_LT(angle(goal.last().pose.orientation, target), 1e-6);
}

TEST_F(RvizView, SceneIsTheCollisionFunctionalitysObstacles) {
  // Latched: a late subscriber (RViz started after the view) gets it at once.
  Latest<visualization_msgs::MarkerArray> scene("/scene_obstacles");
  ASSERT_TRUE(scene.waitFor([](const auto& m) { return m.markers.size() == 2; }, 10s));
  const auto m = scene.last();
  EXPECT_EQ(m.markers[0].action, visualization_msgs::Marker::DELETEALL);
  const auto& table = m.markers[1];  // cfg/scenes/default.xml: the half-space z < 0
  EXPECT_EQ(table.ns, "table");
  EXPECT_EQ(table.type, visualization_msgs::Marker::CUBE);
  EXPECT_EQ(table.header.frame_id, "base_link");
  EXPECT_NEAR(table.pose.position.z + table.scale.z / 2, 0.0, 1e-12);  // top face at z = 0
  EXPECT_GT(table.scale.x, 1.0);
  EXPECT_GT(table.color.a, 0.0);
}

}  // namespace
