// The ROS bridge against myp-sim-node over a real ROS master (ROS_MASTER_URI, started by
// scripts/test-all.sh on a free loopback port). Each test runs its own node in its own namespace.
#include <arpa/inet.h>
#include <fp_core_msgs/JointAngles.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <signal.h>
#include <std_msgs/UInt64.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "ChildProcess.hpp"  // test/common
#include "PrivateRosMaster.hpp"
#include "WaitUntil.hpp"
#include "star/ArmInterface.hpp"
#include "star/ArmKinematicsInterface.hpp"
#include "star/Deployment.hpp"

namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

// This test process as a ROS node (the bridge plugin may have started it already).
void ensureRosNode() {
  if (ros::isInitialized()) return;
  int argc = 0;
  ros::init(argc, nullptr, "star_ros_test",
            ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
}

using startest::waitUntil;

// The master says `node` subscribes to `topic` (getSystemState).
bool subscribes(const std::string& node, const std::string& topic) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", args, result, payload, false)) return false;
  XmlRpc::XmlRpcValue& subscribers = payload[1];
  for (int i = 0; i < subscribers.size(); ++i) {
    if (std::string(subscribers[i][0]) != topic) continue;
    for (int k = 0; k < subscribers[i][1].size(); ++k)
      if (std::string(subscribers[i][1][k]) == node) return true;
  }
  return false;
}

// myp-sim-node in a child process, with private parameters; killed when the test ends.
class SimNodeProcess {
 public:
  explicit SimNodeProcess(const std::vector<std::string>& params)
      : ns_(uniqueNamespace()), process_(arguments(ns_, params), logFor(ns_)) {
    if (!process_.waitForOutput("serving", 15s))
      ADD_FAILURE() << "myp-sim-node did not start; its log: " << process_.logFile();
  }
  const std::string& ns() const { return ns_; }
  bool alive() const { return process_.alive(); }

 private:
  static std::string uniqueNamespace() {
    static int counter = 0;
    return "/star_test_" + std::to_string(getpid()) + "_" + std::to_string(++counter);
  }
  static std::string logFor(const std::string& ns) {
    return ::testing::TempDir() + "/myp_sim" + ns.substr(1) + ".log";
  }
  static std::vector<std::string> arguments(const std::string& ns,
                                            const std::vector<std::string>& params) {
    std::vector<std::string> args = {STAR_BIN_DIR "/myp-sim-node", "__name:=myp_sim" + ns.substr(1),
                                     "_namespace:=" + ns};
    args.insert(args.end(), params.begin(), params.end());
    return args;
  }
  std::string ns_;
  startest::ChildProcess process_;
};

struct Bridge {
  star::RealtimeClock clock;
  star::PluginLoader loader{{STAR_BUILD_LIB_DIR}};
  std::shared_ptr<star::ArmInterface> arm;
  std::shared_ptr<star::ArmKinematicsInterface> kinematics;
  star::Status status = star::Status::Ok();

  explicit Bridge(const std::vector<std::pair<std::string, std::string>>& props) {
    auto k = loader.create<star::ArmKinematicsInterface>("arm_prob3_kinematics");
    auto a = loader.create<star::ArmInterface>("arm_prob3_ros");
    if (!k || !a) {
      status = star::Status::Failure("plugins not found");
      return;
    }
    kinematics = k.value();
    kinematics->properties().find("Urdf")->setFromText(STAR_SOURCE_DIR "/urdf/prob3.urdf");
    status = kinematics->configure({&clock, nullptr, "k"});
    if (!status) return;
    arm = a.value();
    for (const auto& [key, value] : props)
      if (star::Status s = arm->properties().find(key)->setFromText(value); !s) status = s;
    if (status) status = arm->configure({&clock, nullptr, "ArmInterface"});
  }
  star::ArmResult connect() {
    return arm->connect({kinematics->jointNames(), kinematics->limits()});
  }
  ~Bridge() {
    if (arm) arm->cleanupHook();
  }
};

TEST(RosBridge, ConnectsAndReadsTheReadyPose) {
  SimNodeProcess node({});
  Bridge b({{"Namespace", node.ns()}});
  ASSERT_TRUE(b.status.ok()) << b.status.message();
  EXPECT_EQ(b.arm->status(), star::ArmStatusCode::Disconnected);
  const star::ArmResult r = b.connect();
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(b.arm->status(), star::ArmStatusCode::Ready);
  std::this_thread::sleep_for(100ms);
  star::manipulation_msgs::JointState s;
  ASSERT_TRUE(b.arm->readJointState(s).ok());
  const std::vector<double> ready = {0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0};
  ASSERT_EQ(s.positions.size(), 6u);
  for (size_t j = 0; j < 6; ++j) EXPECT_NEAR(s.positions[j], ready[j], 1e-5) << j;
  EXPECT_TRUE(b.arm->stop().ok());
}

TEST(RosBridge, WithoutFreshJointStatesItReadsTheActuators) {
  // joint_states every 5 s (stale at once), and in degrees while the bridge expects radians:
  // right values can only come from read_actuator_position.
  SimNodeProcess node({"_rate:=0.2", "_joint_state_units:=deg"});
  Bridge b({{"Namespace", node.ns()}, {"StateTimeout", "0.05"}});
  ASSERT_TRUE(b.status.ok()) << b.status.message();
  ASSERT_TRUE(b.connect().ok());
  std::this_thread::sleep_for(200ms);
  star::manipulation_msgs::JointState s;
  const star::ArmResult r = b.arm->readJointState(s);
  ASSERT_TRUE(r.ok()) << r.message;
  const std::vector<double> ready = {0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0};
  ASSERT_EQ(s.positions.size(), 6u);
  for (size_t j = 0; j < 6; ++j) EXPECT_NEAR(s.positions[j], ready[j], 1e-5) << j;
}

TEST(RosBridge, NoNodeOrRefusedCallsAreClearErrors) {
  {
    Bridge b({{"Namespace", "/nobody_here"}, {"CallTimeout", "0.3"}});
    ASSERT_TRUE(b.status.ok()) << b.status.message();
    const star::ArmResult r = b.connect();
    EXPECT_FALSE(r.ok());
    EXPECT_THAT(r.message, HasSubstr("/nobody_here/core/connect is not offered"));
  }
  SimNodeProcess refusing({"_refuse_calls:=true"});
  Bridge b({{"Namespace", refusing.ns()}});
  const star::ArmResult r = b.connect();
  EXPECT_FALSE(r.ok());
  EXPECT_THAT(r.message, HasSubstr("core/connect"));
  SimNodeProcess slow({"_delay:=2.0"});
  Bridge c({{"Namespace", slow.ns()}, {"CallTimeout", "0.5"}});
  const auto t0 = std::chrono::steady_clock::now();
  const star::ArmResult timeout = c.connect();
  EXPECT_FALSE(timeout.ok());
  EXPECT_THAT(timeout.message, HasSubstr("no answer within 500 ms"));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
}

TEST(RosBridge, DegreesAndSignsOnTheWire) {
  SimNodeProcess node({"_joint_signs:=[-1.0, 1.0, 1.0, 1.0, 1.0, 1.0]"});
  Bridge b({{"Namespace", node.ns()}, {"JointSigns", "-1 1 1 1 1 1"}});
  ASSERT_TRUE(b.status.ok()) << b.status.message();
  ASSERT_TRUE(b.connect().ok());
  std::vector<fp_core_msgs::JointAngles> seen;
  std::mutex m;
  ros::NodeHandle nh;
  auto sub = nh.subscribe<fp_core_msgs::JointAngles>(
      "/myp_sim" + node.ns().substr(1) + "/received_move_joint", 10,
      [&](const fp_core_msgs::JointAngles::ConstPtr& msg) {
        std::lock_guard<std::mutex> l(m);
        seen.push_back(*msg);
      });
  ASSERT_TRUE(waitUntil([&] { return sub.getNumPublishers() > 0; }, 20s))
      << "the subscription never connected";
  const std::vector<double> target = {0.01, 0.31, 1.29, 0.0, 1.5415927, 0.02};
  ASSERT_TRUE(
      b.arm->sendJointSetpoint(target, std::vector<double>(6, 0.0), std::vector<double>(6, 0.0))
          .ok());
  for (int i = 0; i < 100; ++i) {
    {
      std::lock_guard<std::mutex> l(m);
      if (!seen.empty()) break;
    }
    std::this_thread::sleep_for(10ms);
  }
  std::lock_guard<std::mutex> l(m);
  ASSERT_FALSE(seen.empty());
  const auto& deg = seen.front().positions;
  ASSERT_EQ(deg.size(), 6u);
  EXPECT_NEAR(deg[0], -0.01 * 180 / M_PI, 1e-4);  // sign -1 on joint 1
  EXPECT_NEAR(deg[1], 0.31 * 180 / M_PI, 1e-4);
  EXPECT_NEAR(deg[2], 1.29 * 180 / M_PI, 1e-4);
  EXPECT_NEAR(deg[5], 0.02 * 180 / M_PI, 1e-4);
}

struct RunResult {
  star::Status loaded = star::Status::Ok();
  star::DeploymentOutcome outcome;
  nlohmann::json result;  // the result line
  double seconds = 0;
};

RunResult runDeployment(const std::string& ns, const std::vector<std::string>& sets) {
  RunResult out;
  star::RealtimeClock clock;
  star::Runtime runtime(clock, star::PluginLoader({STAR_BUILD_LIB_DIR}));
  auto spec = star::parseDeployment(STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_sim.xml");
  std::vector<star::Override> overrides{
      star::parseOverride("ArmDriver.ArmInterface.Namespace=" + ns).value()};
  for (const auto& s : sets) overrides.push_back(star::parseOverride(s).value());
  star::Deployment d(runtime);
  out.loaded = d.load(spec.value(), overrides);
  if (!out.loaded) return out;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(d.start().ok());
  out.outcome = runtime.waitForOutcome();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const star::Status stopped = d.stop();
  out.result = nlohmann::json::parse(d.resultLine(out.outcome, stopped));
  return out;
}

TEST(RosBridge, LineMotionThroughTheSimulatedNodeReachesTheGoal) {
  SimNodeProcess node({});
  RunResult r = runDeployment(node.ns(), {});
  ASSERT_TRUE(r.loaded.ok()) << r.loaded.message();
  ASSERT_EQ(r.outcome.kind, star::DeploymentOutcome::Kind::Done) << r.outcome.message;
  EXPECT_TRUE(r.outcome.success) << r.outcome.message;
  const auto& j = r.result;
  EXPECT_EQ(j["result"], "done");
  EXPECT_TRUE(j["goal_reached"].get<bool>());
  EXPECT_LT(j["final_position_error_m"].get<double>(), 0.001);
}

// The number of move_joint calls the node has seen (latched topic), -1 if none came.
long moveJointCalls(const std::string& nodeNs) {
  ensureRosNode();
  ros::NodeHandle nh;
  std::atomic<long> count{-1};
  auto sub = nh.subscribe<std_msgs::UInt64>(
      "/myp_sim" + nodeNs.substr(1) + "/move_joint_calls", 1,
      [&](const std_msgs::UInt64::ConstPtr& m) { count = long(m->data); });
  for (int i = 0; i < 100 && count < 0; ++i) {
    ros::spinOnce();
    std::this_thread::sleep_for(10ms);
  }
  return count;
}

TEST(RosBridge, RefusedMoveStopsTheDriver) {
  SimNodeProcess node({"_fail_after:=40"});
  RunResult r = runDeployment(node.ns(), {});
  ASSERT_TRUE(r.loaded.ok()) << r.loaded.message();
  // The driver's error reaches the runner directly, or through ToolInput's result: either way
  // the run fails, says why, and the result line has ToolInput's fields.
  EXPECT_FALSE(r.outcome.success);
  EXPECT_THAT(r.outcome.message, HasSubstr("success=false: fault injection"));
  EXPECT_EQ(r.result["result"], "failed") << r.result.dump();
  EXPECT_THAT(r.result["reason"].get<std::string>(), HasSubstr("success=false: fault injection"));
  EXPECT_FALSE(r.result["goal_reached"].get<bool>());
  EXPECT_LT(r.seconds, 5.0);
  // 40 accepted, the 41st refused, and no further command.
  EXPECT_EQ(moveJointCalls(node.ns()), 41);
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(moveJointCalls(node.ns()), 41);
}

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// star-deploy with these arguments in a child process: stdout in the ChildProcess's log, stderr
// in a file of its own, so that the result line can be checked to be the last line of stdout.
class DeployProcess : public startest::ChildProcess {
 public:
  DeployProcess(const std::vector<std::string>& args, const std::string& tag)
      : ChildProcess(withProgram(args, errFile(tag)), ::testing::TempDir() + "/star_deploy_" + tag +
                                                          "_" + std::to_string(getpid()) + ".log"),
        err_(errFile(tag)) {}
  // stderr and stdout.
  std::string output() const { return readFile(err_) + ChildProcess::output(); }
  std::string stdoutText() const { return ChildProcess::output(); }
  bool waitForLog(const std::string& text, std::chrono::milliseconds bound) const {
    const auto until = std::chrono::steady_clock::now() + bound;
    do {
      if (output().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(20ms);
    } while (std::chrono::steady_clock::now() < until);
    return false;
  }
  // The last line of stdout as JSON (discarded if it is none).
  nlohmann::json result() const {
    std::string out = stdoutText();
    while (!out.empty() && out.back() == '\n') out.pop_back();
    const size_t nl = out.rfind('\n');
    return nlohmann::json::parse(nl == std::string::npos ? out : out.substr(nl + 1), nullptr,
                                 false);
  }

 private:
  static std::string errFile(const std::string& tag) {
    return ::testing::TempDir() + "/star_deploy_" + tag + "_" + std::to_string(getpid()) + ".err";
  }
  static std::vector<std::string> withProgram(const std::vector<std::string>& args,
                                              const std::string& err) {
    std::vector<std::string> argv = {"/bin/sh", "-c", "exec \"$0\" \"$@\" 2>" + err,
                                     STAR_BIN_DIR "/star-deploy"};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }
  std::string err_;
};

void expectResultLine(const DeployProcess& p, const std::string& result, const std::string& names) {
  const nlohmann::json j = p.result();
  ASSERT_TRUE(j.is_object()) << "no result line last on stdout:\n" << p.output();
  EXPECT_EQ(j["result"], result) << j.dump();
  EXPECT_THAT(j["reason"].get<std::string>(), HasSubstr(names)) << j.dump();
}

TEST(RosBridge, RunSimplePathModeSendsEachTrajectoryOnceAndReachesTheGoal) {
  SimNodeProcess node({});
  RunResult r = runDeployment(node.ns(), {"ArmDriver.ArmInterface.StreamMode=run_simple_path"});
  ASSERT_TRUE(r.loaded.ok()) << r.loaded.message();
  ASSERT_EQ(r.outcome.kind, star::DeploymentOutcome::Kind::Done) << r.outcome.message;
  EXPECT_TRUE(r.outcome.success) << r.outcome.message;
  const auto& j = r.result;
  EXPECT_LT(j["final_position_error_m"].get<double>(), 0.001);
  EXPECT_EQ(moveJointCalls(node.ns()), -1);  // the path went at once: no move_joint at all
}

TEST(RosBridge, LostMasterIsReportedByTheBridge) {
  startest::PrivateRosMaster master;
  {
    SimNodeProcess node({});
    DeployProcess run(
        {STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_sim.xml", "--set",
         "ArmDriver.ArmInterface.Namespace=" + node.ns(), "--set", "ToolInput.SpeedScale=0.2"},
        "lost_master");
    ASSERT_TRUE(run.waitForLog("waypoint", 30s)) << run.output();  // moving
    master.kill();
    const int code = run.wait(20s);
    EXPECT_EQ(code, 1) << run.output();
    EXPECT_THAT(run.output(), HasSubstr("is gone"));
  }
}

TEST(RosBridge, NodeDyingMidMotionIsAnErrorWithinTheTimeout) {
  SimNodeProcess node({"_die_after:=40"});
  RunResult r = runDeployment(node.ns(), {"ArmDriver.ArmInterface.CallTimeout=0.5"});
  ASSERT_TRUE(r.loaded.ok()) << r.loaded.message();
  // The driver's error reaches the runner directly, or through ToolInput's result: either way
  // the run fails and says why.
  EXPECT_FALSE(r.outcome.success);
  EXPECT_THAT(r.outcome.message, HasSubstr("move_joint"));
  EXPECT_EQ(r.result["result"], "failed") << r.result.dump();
  EXPECT_THAT(r.result["reason"].get<std::string>(), HasSubstr("move_joint"));
  EXPECT_LT(r.seconds, 5.0);
  EXPECT_FALSE(node.alive());
}

// Runs a program and returns its stdout.
std::string capture(const std::string& command) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  pclose(p);
  return out;
}

TEST(RosTransport, DriverAndInputInTwoProcessesReachTheGoal) {
  SimNodeProcess node({});
  const std::vector<std::string> remap = {"--set", "ArmDriver.ArmInterface.Namespace=" + node.ns()};
  DeployProcess driver(
      {STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_driver.xml", remap[0], remap[1]}, "driver");
  // joint_state is a standard sensor_msgs/JointState on ROS, as rostopic and rosbag see it.
  std::atomic<int> states{0};
  ensureRosNode();
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  auto sub = nh.subscribe<sensor_msgs::JointState>(
      "/joint_state", 10, [&](const sensor_msgs::JointState::ConstPtr& m) {
        if (m->position.size() == 6 && m->name.front() == "prob3_joint1") ++states;
      });
  for (int i = 0; i < 300 && states == 0; ++i) std::this_thread::sleep_for(20ms);
  EXPECT_GT(states.load(), 0) << driver.output();
  // And rosbag records the run, as a user would: rosbag record, then the bag read back.
  const std::string bag = ::testing::TempDir() + "/star_run_" + std::to_string(getpid()) + ".bag";
  std::remove(bag.c_str());
  startest::ChildProcess recorder(
      {"/usr/bin/rosbag", "record", "-O", bag, "/joint_state", "/arm_status",
       "__name:=star_test_record_" + std::to_string(getpid())},
      bag + ".log");
  recorder.waitForOutput("Recording to", 5s);
  const std::string recorderNode = "/star_test_record_" + std::to_string(getpid());
  ASSERT_TRUE(waitUntil(
      [&] {
        return subscribes(recorderNode, "/joint_state") && subscribes(recorderNode, "/arm_status");
      },
      20s))
      << "rosbag never subscribed";
  DeployProcess input({STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_input.xml"}, "input");
  const int code = input.wait(30s);
  const std::string out = input.output();
  EXPECT_EQ(code, 0) << out << "\n--- driver:\n" << driver.output();
  EXPECT_THAT(out, HasSubstr("\"goal_reached\":true"));
  // A few more joint states, at rest, before the recording ends.
  const int seenAtTheEnd = states.load();
  EXPECT_TRUE(waitUntil([&] { return states.load() >= seenAtTheEnd + 5; }, 20s));
  recorder.interrupt();
  EXPECT_EQ(recorder.wait(10s), 0) << recorder.output();
  driver.interrupt();
  EXPECT_EQ(driver.wait(10s), 130) << driver.output();
  // Both processes end with their result line: the input's goals, the driver's own fields.
  expectResultLine(input, "done", "every goal reached");
  expectResultLine(driver, "interrupted", "stopped by SIGINT");
  EXPECT_EQ(driver.result()["motions_done"], 1) << driver.stdoutText();

  const std::string summary =
      capture("/usr/bin/python3 " STAR_SOURCE_DIR "/test/ros/read_bag.py " + bag);
  const auto j = nlohmann::json::parse(summary, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << summary << "\n" << recorder.output();
  EXPECT_EQ(j["topics"]["/joint_state"]["type"], "sensor_msgs/JointState") << summary;
  EXPECT_GT(j["topics"]["/joint_state"]["count"].get<int>(), 10) << summary;
  EXPECT_EQ(j["topics"]["/arm_status"]["type"], "star_manipulation_msgs/ArmStatus") << summary;
  const auto& last = j["last_joint_state"];
  ASSERT_TRUE(last.is_object()) << summary;
  EXPECT_EQ(last["name"][0], "prob3_joint1");
  EXPECT_EQ(last["name"][5], "prob3_joint6");
  // The arm was at rest at the end: the last recorded state is where the result says it ended.
  // The result is the line of stdout that is a JSON object (the log shares the file).
  nlohmann::json result;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("{\"", 0) == 0) result = nlohmann::json::parse(line, nullptr, false);
  ASSERT_TRUE(result.is_object()) << out;
  for (size_t i = 0; i < 6; ++i)
    EXPECT_NEAR(last["position"][i].get<double>(), result["final_joints"][i].get<double>(), 1e-3)
        << "joint " << i + 1;
  const std::vector<int> seen = j["arm_status_states"].get<std::vector<int>>();
  EXPECT_NE(std::find(seen.begin(), seen.end(), 1), seen.end()) << "no MOVING in " << summary;
  EXPECT_NE(std::find(seen.begin(), seen.end(), 2), seen.end()) << "no DONE in " << summary;
}

// Issue 11, item 11: a second driver against the same robot is refused at connect, naming the
// first (the lease on the master); a driver killed with SIGKILL leaves its lease behind, and
// the next driver takes it over, since the killed node no longer answers.
TEST(RosBridge, ASecondDriverIsRefusedNamingTheFirstAndAKilledDriversLeaseIsTakenOver) {
  SimNodeProcess node({});
  const std::string lease = node.ns() + "/star_driver_lease";
  DeployProcess first({STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_driver.xml", "--set",
                       "ArmDriver.ArmInterface.Namespace=" + node.ns()},
                      "lease_first");
  ASSERT_TRUE(first.waitForLog("(READY)", 20s)) << first.output();
  ensureRosNode();
  std::string holder;
  ASSERT_TRUE(ros::param::get(lease, holder)) << "no lease " << lease;
  ASSERT_FALSE(holder.empty());

  DeployProcess second({STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_sim.xml", "--set",
                        "ArmDriver.ArmInterface.Namespace=" + node.ns()},
                       "lease_second");
  EXPECT_EQ(second.wait(30s), 1) << second.output();
  expectResultLine(second, "failed", "another driver holds the robot");
  EXPECT_THAT(second.result()["reason"].get<std::string>(), HasSubstr(holder));
  EXPECT_EQ(second.result()["motions_done"], 0);
  EXPECT_EQ(moveJointCalls(node.ns()), -1);  // nothing moved
  EXPECT_TRUE(first.alive());

  kill(first.pid(), SIGKILL);
  EXPECT_EQ(first.wait(10s), 128 + SIGKILL);
  {
    Bridge third({{"Namespace", node.ns()}});
    ASSERT_TRUE(third.status.ok()) << third.status.message();
    const star::ArmResult r = third.connect();
    ASSERT_TRUE(r.ok()) << r.message;
    std::string now;
    ASSERT_TRUE(ros::param::get(lease, now));
    EXPECT_EQ(now, ros::this_node::getName());
    third.arm->disconnect();  // disconnect releases it
    EXPECT_FALSE(ros::param::has(lease));
  }
}

// Issue 11, item 15: a node publishing degrees on joint_states to a bridge set to radians is
// named as a probable unit mismatch before anything moves.
TEST(RosBridge, DegreesOnJointStatesAreNamedAsAUnitMismatchAndNothingMoves) {
  SimNodeProcess node({"_joint_state_units:=deg"});
  RunResult r = runDeployment(node.ns(), {"ArmDriver.ArmInterface.StateTimeout=1.0"});
  ASSERT_TRUE(r.loaded.ok()) << r.loaded.message();
  EXPECT_FALSE(r.outcome.success);
  EXPECT_EQ(r.result["result"], "failed") << r.result.dump();
  const std::string reason = r.result["reason"];
  EXPECT_THAT(reason, HasSubstr("far outside its limits"));
  EXPECT_THAT(reason, HasSubstr("probably a unit mismatch"));
  EXPECT_THAT(reason, HasSubstr("JointStateUnits"));
  EXPECT_EQ(moveJointCalls(node.ns()), -1);
}

// Issue 11, item 5: ToolInput alone (the two-process deployment) with no driver: it gives up
// after DriverTimeout and says that nothing subscribes to tool_command; while it waits it does
// not spin (its CPU time stays far below the time it waited).
TEST(RosTransport, InputWithoutADriverTimesOutNamingTheTopic) {
  DeployProcess input({STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_input.xml", "--set",
                       "ToolInput.DriverTimeout=2"},
                      "no_driver");
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(input.wait(30s), 1) << input.output();
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 2s);
  expectResultLine(input, "timeout", "no status from the driver on topic 'arm_status'");
  EXPECT_THAT(input.result()["reason"].get<std::string>(),
              HasSubstr("nothing subscribes to topic 'tool_command' (transport ros)"));
  EXPECT_EQ(input.result()["goals_reached"], 0);
}

// The driver's status reaches ToolInput, but its subscription to tool_command does not (here it
// listens on another topic; in a real start it connects some time after its first status):
// ToolInput does not send its first goal into nothing, it waits for a subscriber and then gives
// up after DriverTimeout, saying so.
TEST(RosTransport, InputWaitsForASubscriberBeforeItsFirstGoal) {
  SimNodeProcess node({});
  std::ifstream in(STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_driver.xml");
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string port = R"(<subscriber name="tool_command" transport="ros"/>)";
  const size_t at = xml.find(port);
  ASSERT_NE(at, std::string::npos) << "prob3_ros_driver.xml has no tool_command subscriber";
  xml.replace(at, port.size(),
              R"(<subscriber name="tool_command" topic="elsewhere" transport="ros"/>)");
  const std::string file =
      ::testing::TempDir() + "/deaf_driver_" + std::to_string(getpid()) + ".xml";
  std::ofstream(file) << xml;
  DeployProcess driver({file, "--set", "ArmDriver.ArmInterface.Namespace=" + node.ns()},
                       "deaf_driver");
  ASSERT_TRUE(driver.waitForLog("(READY)", 20s)) << driver.output();
  DeployProcess input({STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_input.xml", "--set",
                       "ToolInput.DriverTimeout=3"},
                      "unheard_input");
  EXPECT_EQ(input.wait(30s), 1) << input.output();
  expectResultLine(input, "timeout", "the driver's status came on topic 'arm_status', but");
  EXPECT_THAT(input.result()["reason"].get<std::string>(),
              HasSubstr("nothing subscribes to topic 'tool_command' (transport ros)"));
  EXPECT_EQ(input.result()["goals_reached"], 0);
  EXPECT_THAT(driver.output(), ::testing::Not(HasSubstr("command 1")));
  std::remove(file.c_str());
}

// The CPU time (user + system) a process has used so far, in seconds.
double cpuSeconds(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::istringstream fields(stat.substr(stat.rfind(')') + 2));
  std::string skip;
  for (int i = 3; i < 14; ++i) fields >> skip;  // fields 3..13
  double utime = 0, stime = 0;
  fields >> utime >> stime;
  return (utime + stime) / double(sysconf(_SC_CLK_TCK));
}

// The driver killed with SIGKILL mid-motion: the input ends with a timeout within the rest of
// the planned motion plus GoalTimeoutMargin, and does not spin while it waits.
TEST(RosTransport, DriverKilledMidMotionEndsTheInputWithATimeout) {
  SimNodeProcess node({});
  DeployProcess driver({STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_driver.xml", "--set",
                        "ArmDriver.ArmInterface.Namespace=" + node.ns()},
                       "killed_driver");
  ASSERT_TRUE(driver.waitForLog("(READY)", 20s)) << driver.output();
  DeployProcess input({STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_input.xml", "--set",
                       "ToolInput.SpeedScale=0.3", "--set", "ToolInput.GoalTimeoutMargin=1"},
                      "orphaned_input");
  ASSERT_TRUE(driver.waitForLog("waypoint", 20s)) << driver.output();
  kill(driver.pid(), SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  const double cpuBefore = cpuSeconds(input.pid());
  std::this_thread::sleep_for(1s);
  const double waitingCpu = cpuSeconds(input.pid()) - cpuBefore;
  EXPECT_LT(waitingCpu, 0.5) << "ToolInput used " << waitingCpu << " s of CPU in 1 s of waiting";
  EXPECT_EQ(input.wait(30s), 1) << input.output();
  EXPECT_LT(std::chrono::steady_clock::now() - killed, 15s);
  expectResultLine(input, "timeout", "goal 1: no progress or end reported by the driver");
  EXPECT_EQ(input.result()["goal_reached"], false);
}

// The simulated clock jumps whenever every thread of the process waits: it cannot wait for
// another process (it would race through its periods and time out at once), nor drive the
// robot's node. Refused before anything starts, naming the port or the plugin.
TEST(RosTransport, TheSimulatedClockIsRefusedOverRos) {
  DeployProcess input(
      {STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_input.xml", "--clock", "simulated"},
      "simulated_input");
  EXPECT_EQ(input.wait(30s), 2) << input.output();
  EXPECT_THAT(
      input.output(),
      HasSubstr("prob3_ros_input.xml:11: port 'ToolInput.ToolInputCommandActivity.arm_status'"));
  EXPECT_THAT(input.output(), HasSubstr("transport 'ros' needs the realtime clock"));
  DeployProcess driver(
      {STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_sim.xml", "--clock", "simulated"},
      "simulated_bridge");
  EXPECT_EQ(driver.wait(30s), 2) << driver.output();
  EXPECT_THAT(driver.output(), HasSubstr("ArmInterface"));
  EXPECT_THAT(driver.output(), HasSubstr("clock cannot drive it"));
}

// What answers at the master's address is a plain web server, no ROS master: roscpp would retry
// for ever; myp-sim-node says so within its 10 s and ends with 2.
TEST(MypSimNode, APlainHttpServerAsItsMasterEndsItWithinItsBound) {
  const int listener = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(listener, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  getsockname(listener, reinterpret_cast<sockaddr*>(&a), &len);
  ASSERT_EQ(listen(listener, 16), 0);
  std::atomic<bool> quit{false};
  std::thread web([&] {  // answers every request with a page, as any web server would
    while (!quit.load()) {
      timeval tv{0, 100000};
      fd_set set;
      FD_ZERO(&set);
      FD_SET(listener, &set);
      if (select(listener + 1, &set, nullptr, nullptr, &tv) <= 0) continue;
      const int c = accept(listener, nullptr, nullptr);
      char buf[4096];
      [[maybe_unused]] const ssize_t n = recv(c, buf, sizeof buf, 0);
      const char page[] = "HTTP/1.0 200 OK\r\nContent-Type: text/html\r\n\r\n<html>hello</html>";
      [[maybe_unused]] const ssize_t w = send(c, page, sizeof page - 1, MSG_NOSIGNAL);
      close(c);
    }
  });
  const std::string master = "http://127.0.0.1:" + std::to_string(ntohs(a.sin_port));
  const auto t0 = std::chrono::steady_clock::now();
  startest::ChildProcess node({STAR_BIN_DIR "/myp-sim-node", "__master:=" + master},
                              ::testing::TempDir() + "/myp_plain_http.log");
  const int code = node.wait(std::chrono::seconds(30));
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  quit.store(true);
  web.join();
  close(listener);
  EXPECT_EQ(code, 2) << node.output();
  EXPECT_THAT(node.output(), HasSubstr("no ROS master answers at " + master));
  EXPECT_LT(took, 20.0);
}

}  // namespace
