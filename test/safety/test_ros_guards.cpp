// The driver's guards over ROS, through star-deploy (prob3_ros_sim.xml) and myp-sim-node in
// child processes, against the ROS master of ROS_MASTER_URI: that stop and disconnect reach the
// robot, on a signal mid-motion and on a fault, and nothing is sent after the stop. What the
// robot received is read from myp-sim-node's log: a line per stop and disconnect call, with
// the move_joint calls before it, and the totals when it ends.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <regex>
#include <thread>

#include "ChildProcess.hpp"  // test/common
#include "PrivateRosMaster.hpp"

namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

std::string uniqueTag() {
  static int counter = 0;
  return "star_safety_" + std::to_string(getpid()) + "_" + std::to_string(++counter);
}

// What myp-sim-node counted until it ended.
struct RobotCalls {
  int moves = -1, stops = -1, disconnects = -1;
  int movesBeforeLastStop = -1;
};

// myp-sim-node in its own namespace.
class SimNode {
 public:
  explicit SimNode(const std::vector<std::string>& params)
      : tag_(uniqueTag()),
        process_(arguments(tag_, params), ::testing::TempDir() + "/" + tag_ + ".log") {
    if (!process_.waitForOutput("serving", 15s))
      ADD_FAILURE() << "myp-sim-node did not start: " << process_.output();
  }
  std::string ns() const { return "/" + tag_; }
  pid_t pid() const { return process_.pid(); }

  // Ends the node (SIGINT) and reads what it counted.
  RobotCalls finish() {
    process_.interrupt();
    EXPECT_EQ(process_.wait(10s), 0) << process_.output();
    const std::string log = process_.output();
    RobotCalls c;
    std::smatch m;
    if (std::regex_search(
            log, m,
            std::regex(R"(ending after (\d+) move_joint, (\d+) stop, (\d+) disconnect calls)"))) {
      c.moves = std::stoi(m[1]);
      c.stops = std::stoi(m[2]);
      c.disconnects = std::stoi(m[3]);
    } else {
      ADD_FAILURE() << "no totals in myp-sim-node's log:\n" << log;
    }
    const std::regex stopLine(R"(core/stop call \d+ \(after (\d+) move_joint calls\))");
    for (auto it = std::sregex_iterator(log.begin(), log.end(), stopLine);
         it != std::sregex_iterator(); ++it)
      c.movesBeforeLastStop = std::stoi((*it)[1]);
    return c;
  }
  std::string output() const { return process_.output(); }

 private:
  static std::vector<std::string> arguments(const std::string& tag,
                                            const std::vector<std::string>& params) {
    std::vector<std::string> args = {STAR_BIN_DIR "/myp-sim-node", "__name:=myp_" + tag,
                                     "_namespace:=/" + tag};
    args.insert(args.end(), params.begin(), params.end());
    return args;
  }
  std::string tag_;
  startest::ChildProcess process_;
};

// star-deploy running prob3_ros_sim.xml against the node.
class Deploy : public startest::ChildProcess {
 public:
  Deploy(const SimNode& node, const std::vector<std::string>& sets)
      : ChildProcess(arguments(node, sets),
                     ::testing::TempDir() + "/deploy" + node.ns().substr(1) + ".log") {}

 private:
  static std::vector<std::string> arguments(const SimNode& node,
                                            const std::vector<std::string>& sets) {
    std::vector<std::string> a = {STAR_BIN_DIR "/star-deploy",
                                  STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_sim.xml", "--set",
                                  "ArmDriver.ArmInterface.Namespace=" + node.ns()};
    for (const auto& s : sets) {
      a.push_back("--set");
      a.push_back(s);
    }
    return a;
  }
};

// The robot was stopped (besides the stop at connect, which makes the stop's own connection)
// and disconnected once, and no move_joint came after the last stop.
void expectStoppedAndDisconnected(const RobotCalls& c, bool moved, bool disconnected = true) {
  EXPECT_GE(c.stops, 2) << "the stop at connect and at least one after the motion";
  if (disconnected) {
    EXPECT_EQ(c.disconnects, 1);
  }
  EXPECT_EQ(c.movesBeforeLastStop, c.moves) << "move_joint calls after the last stop";
  if (moved) {
    EXPECT_GT(c.moves, 10);
  }
}

// Well into the motion: the third progress line (one every 0.25 s).
bool wellIntoTheMotion(const startest::ChildProcess& run) {
  const auto until = std::chrono::steady_clock::now() + 30s;
  auto progressLines = [&] {
    const std::string out = run.output();
    int n = 0;
    for (size_t at = out.find("mm to the goal"); at != std::string::npos;
         at = out.find("mm to the goal", at + 1))
      ++n;
    return n;
  };
  while (progressLines() < 3 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(20ms);
  return progressLines() >= 3;
}

// A signal while the arm moves (slowly: SpeedScale 0.2): star-deploy ends with 130, and stop and
// disconnect reached the robot, nothing after them.
void interruptMidMotion(int signal) {
  SimNode node({});
  Deploy run(node, {"ToolInput.SpeedScale=0.2"});
  ASSERT_TRUE(wellIntoTheMotion(run)) << run.output();
  kill(run.pid(), signal);
  EXPECT_EQ(run.wait(20s), 130) << run.output();
  EXPECT_THAT(run.output(), ::testing::Not(HasSubstr("done in")));  // it was still moving
  expectStoppedAndDisconnected(node.finish(), true);
}

TEST(SafetyRos, SigintMidMotionStopsAndDisconnectsTheRobot) { interruptMidMotion(SIGINT); }

TEST(SafetyRos, SigtermMidMotionStopsAndDisconnectsTheRobot) { interruptMidMotion(SIGTERM); }

// move_joint answers success=false after 40 calls: the driver's guard stops the robot.
TEST(SafetyRos, RefusedMoveStopsAndDisconnectsTheRobot) {
  SimNode node({"_fail_after:=40"});
  // Slowly, as a late period on a loaded machine must not trip the step check first.
  Deploy run(node, {"ToolInput.SpeedScale=0.2"});
  EXPECT_EQ(run.wait(30s), 1) << run.output();
  EXPECT_THAT(run.output(), HasSubstr("the arm refused the setpoint"));
  const RobotCalls c = node.finish();
  expectStoppedAndDisconnected(c, true);
  EXPECT_EQ(c.moves, 41);  // 40 accepted, the 41st refused, none after
}

// StreamMode run_simple_path, and the robot refuses the path: the driver's guard stops it.
TEST(SafetyRos, RefusedPathStopsAndDisconnectsTheRobot) {
  SimNode node({"_fail_path:=true"});
  Deploy run(node, {"ArmDriver.ArmInterface.StreamMode=run_simple_path"});
  EXPECT_EQ(run.wait(30s), 1) << run.output();
  EXPECT_THAT(run.output(), HasSubstr("the arm refused the trajectory"));
  const RobotCalls c = node.finish();
  expectStoppedAndDisconnected(c, false);
  EXPECT_EQ(c.moves, 0);
}

// StreamMode run_simple_path: the robot takes the whole path and the driver only watches it.
// The path freezes after 30 ticks (0.3 s): TrackingTolerance stops the robot. Slowly, as in
// RefusedMove.
TEST(SafetyRos, FrozenPathTripsTrackingToleranceAndStopsTheRobot) {
  SimNode node({"_freeze_path_after:=30"});
  Deploy run(node,
             {"ArmDriver.ArmInterface.StreamMode=run_simple_path", "ToolInput.SpeedScale=0.2"});
  EXPECT_EQ(run.wait(30s), 1) << run.output();
  EXPECT_THAT(run.output(), HasSubstr("(TrackingTolerance)"));
  const RobotCalls c = node.finish();
  expectStoppedAndDisconnected(c, false);
  EXPECT_EQ(c.moves, 0);
}

// The node freezes for 2 s mid-motion (SIGSTOP, as a robot computer that stalls): the driver's
// setpoints go unanswered, it faults, and its stop, on its own connection and thread, is tried
// again until the node is back and acknowledges it; then disconnect. Nothing moves after it.
TEST(SafetyRos, ANodeThatFreezesMidMotionIsStoppedOnceItAnswersAgain) {
  SimNode node({});
  Deploy run(node, {"ToolInput.SpeedScale=0.2"});
  ASSERT_TRUE(wellIntoTheMotion(run)) << run.output();
  kill(node.pid(), SIGSTOP);
  std::this_thread::sleep_for(2s);
  kill(node.pid(), SIGCONT);
  EXPECT_EQ(run.wait(30s), 1) << run.output();
  EXPECT_THAT(run.output(), ::testing::Not(HasSubstr("not attempted")));
  EXPECT_THAT(run.output(), HasSubstr("core/stop acknowledged at attempt"));
  expectStoppedAndDisconnected(node.finish(), true);
}

// A node that answers every call 0.3 s late (below CallTimeout): the control loop does not wait
// for it; the first setpoint unanswered for SetpointDeadlinePeriods periods is a named fault,
// and the robot is stopped.
TEST(SafetyRos, ASlowNodeIsANamedFaultAndTheRobotIsStopped) {
  SimNode node({"_delay:=0.3"});
  Deploy run(node, {});
  EXPECT_EQ(run.wait(60s), 1) << run.output();
  EXPECT_THAT(run.output(), HasSubstr("too slow to follow the setpoints"));
  EXPECT_THAT(run.output(), ::testing::Not(HasSubstr("done in")));
  expectStoppedAndDisconnected(node.finish(), false);
}

// The node's joint_states goes quiet mid-motion (2 s after connect) while its services answer,
// read_actuator_position 0.3 s late (below CallTimeout): the control loop does not run at the
// node's pace on the fallback read; the first read unanswered for SetpointDeadlinePeriods
// periods is a named fault, and the robot is stopped and disconnected.
TEST(SafetyRos, AQuietAndSlowNodeIsANamedFaultAndTheRobotIsStopped) {
  SimNode node({"_quiet_states_after:=200", "_read_delay:=0.3"});
  Deploy run(node, {"ToolInput.SpeedScale=0.2"});
  EXPECT_EQ(run.wait(60s), 1) << run.output();
  EXPECT_THAT(run.output(), HasSubstr("core/read_actuator_position did not answer within 51 ms"));
  EXPECT_THAT(run.output(), ::testing::Not(HasSubstr("done in")));
  expectStoppedAndDisconnected(node.finish(), false);
}

// The master restarts mid-motion while the node lives (a new master knows none of the node's
// services, so nothing can be looked up any more); then the user stops the run (SIGINT). The
// stop goes over the connection the driver made at connect, which needs no master, and
// reaches the node.
TEST(SafetyRos, AMasterRestartMidMotionStillLetsTheStopReachTheNode) {
  startest::PrivateRosMaster master;
  SimNode node({});
  Deploy run(node, {"ToolInput.SpeedScale=0.2", "ArmDriver.ArmInterface.StopRetryTime=1"});
  ASSERT_TRUE(wellIntoTheMotion(run)) << run.output();
  master.kill();
  master.start();
  std::this_thread::sleep_for(1s);  // past a master check of the driver's
  kill(run.pid(), SIGINT);
  // 130, or 1 when a master check of the driver fell into the gap and faulted first: either
  // way the stop went after the restart.
  const int code = run.wait(30s);
  EXPECT_TRUE(code == 130 || code == 1) << code << "\n" << run.output();
  // Disconnect needs a lookup the new master cannot answer: only the stop is required here.
  expectStoppedAndDisconnected(node.finish(), true, /*disconnected=*/false);
}

// StreamMode run_simple_path: the robot runs the whole path by itself, so a driver that loses
// its master must still tell it to stop, or it runs on.
TEST(SafetyRos, RunSimplePathIsStoppedWhenTheMasterDies) {
  startest::PrivateRosMaster master;
  SimNode node({});
  Deploy run(node, {"ArmDriver.ArmInterface.StreamMode=run_simple_path", "ToolInput.SpeedScale=0.2",
                    "ArmDriver.ArmInterface.StopRetryTime=1"});
  ASSERT_TRUE(wellIntoTheMotion(run)) << run.output();
  master.kill();
  EXPECT_EQ(run.wait(30s), 1) << run.output();
  EXPECT_THAT(run.output(), HasSubstr("is gone"));
  const RobotCalls c = node.finish();
  EXPECT_GE(c.stops, 2) << "the stop at connect and the one when the master went";
}

}  // namespace
