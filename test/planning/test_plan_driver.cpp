// Through the deployment: ArmDriver (its shipped cfg, the simulated arm on the simulated clock,
// DriverRig) takes a JOINT goal behind a post around it; every setpoint it sent to the arm is
// judged collision-free by the independent reference. A LINEAR goal through the post stays
// refused, and a JOINT goal that cannot be reached moves nothing. Then the same through
// star-deploy, the executed trace recorded.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "DriverRig.hpp"
#include "PlanningFixture.hpp"
#include "RealBinaries.hpp"

namespace {

using namespace planningtest;
using startest::ArmStatus;
using startest::DriverRig;
using startest::ToolMotionCommand;
using ::testing::HasSubstr;

const char* kLeft = "0.8 0.3 1.3 0 1.5415927 0";
const Box kPost{"post", {0.08, 0.08, 0.45}, {0.40, 0, 0.225}};

star::Transform3D toolAt(const std::vector<double>& q) {
  auto k = load<star::ArmKinematicsInterface>("arm_prob3_kinematics");
  star::Transform3D t;
  EXPECT_TRUE(k && k->computeDirectKinematics(q, t).ok());
  return t;
}

TEST(PlanDriver, AJointGoalBehindAPostIsReachedAroundIt) {
  const std::vector<Box> boxes{kPost};
  const std::string scene = writeScene("driver_post.xml", boxes);
  const std::vector<double> right = {-0.8, 0.3, 1.3, 0, 1.5415927, 0};
  const star::Transform3D goal = toolAt(right);
  DriverRig rig;
  ASSERT_TRUE(rig.configure({"ArmDriver.Collision.Scene=" + scene,
                             std::string("ArmDriver.ArmInterface.InitialJointPositions=") + kLeft})
                  .ok());
  ASSERT_TRUE(rig.start().ok());
  // The straight line is refused, and nothing moves.
  auto line = rig.waitFor(rig.send(goal, ToolMotionCommand::Motion::Linear));
  ASSERT_TRUE(line.has_value());
  EXPECT_EQ(line->state, ArmStatus::State::Error);
  EXPECT_THAT(line->reason, HasSubstr("scene:post"));
  EXPECT_TRUE(rig.setpoints.empty());
  auto done = rig.waitFor(rig.send(goal, ToolMotionCommand::Motion::Joint));
  ASSERT_TRUE(done.has_value());
  ASSERT_EQ(done->state, ArmStatus::State::Done) << done->reason;
  for (size_t j = 0; j < 6; ++j) EXPECT_NEAR(done->joints[j], right[j], 1e-3) << j;
  ASSERT_GT(rig.setpoints.size(), 100u);
  size_t checked = 0;
  for (const auto& s : rig.setpoints) {
    ASSERT_EQ(referenceCollision(s.positions, boxes), "") << "setpoint " << checked;
    ++checked;
  }
  // It went around: some setpoint left the straight joint-space segment by far.
  double off = 0;
  for (const auto& s : rig.setpoints)
    for (size_t j = 1; j < 6; ++j) off = std::max(off, std::fabs(s.positions[j] - right[j]));
  EXPECT_GT(off, 0.2);
}

TEST(PlanDriver, AnUnreachableJointGoalMovesNothing) {
  const Box crate{"crate", {0.1, 0.1, 0.1}, {0.0, 0.0, 0.0}};
  const std::vector<double> right = {-0.8, 0.3, 1.3, 0, 1.5415927, 0};
  star::Transform3D goal = toolAt(right);
  Box onGoal = crate;
  // Around the gripper, the tool point just below it (inside, it would be refused before IK).
  onGoal.centre = {goal.position()[0], goal.position()[1], 0.27};
  const std::string scene = writeScene("driver_crate.xml", {onGoal});
  DriverRig rig;
  ASSERT_TRUE(rig.configure({"ArmDriver.Collision.Scene=" + scene,
                             std::string("ArmDriver.ArmInterface.InitialJointPositions=") + kLeft})
                  .ok());
  ASSERT_TRUE(rig.start().ok());
  const std::vector<double> before = rig.jointState().positions;
  auto r = rig.waitFor(rig.send(goal, ToolMotionCommand::Motion::Joint));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->state, ArmStatus::State::Error);
  EXPECT_THAT(r->reason, HasSubstr("no JOINT motion to the target: no clear goal"));
  EXPECT_THAT(r->reason, HasSubstr("scene:crate"));
  rig.step(0.5);
  EXPECT_TRUE(rig.setpoints.empty());
  EXPECT_EQ(rig.jointState().positions, before);
  EXPECT_EQ(rig.driver->state(), star::State::Running);
}

// The whole deployment as a user runs it (star-deploy, prob3_sim_analytic: the closed-form IK,
// the simulated arm, ToolInput), the executed trace recorded (--record) and every row of it
// judged by the reference.
TEST(PlanDeployment, AJointGoalBehindAPostIsReachedWithTheExecutedTraceClear) {
  const std::vector<Box> boxes{kPost};
  const std::string scene = writeScene("deploy_post.xml", boxes);
  const std::string trace = ::testing::TempDir() + "plan_deploy_trace.csv";
  const startest::ProgramRun r = startest::runProgram(
      {STAR_DEPLOY_BIN, STAR_SOURCE_DIR "/cfg/deployments/prob3_sim_analytic.xml", "--clock",
       "simulated", "--record", trace, "--set", "ArmDriver.Collision.Scene=" + scene, "--set",
       std::string("ArmDriver.ArmInterface.InitialJointPositions=") + kLeft, "--set",
       "ToolInput.ToolEnd=0.2752471329010534 -0.28340506075249045 0.21401032969417733 "
       "3.141592653589793 0 2.3415926535897933",
       "--set", "ToolInput.MotionType=JOINT"});
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_THAT(r.err, HasSubstr("RRTConnect"));
  EXPECT_THAT(r.out, HasSubstr("\"result\":\"done\""));
  std::ifstream f(trace);
  std::string line;
  std::getline(f, line);  // the header
  size_t rows = 0;
  for (; std::getline(f, line); ++rows) {
    std::istringstream is(line);
    std::string cell;
    std::getline(is, cell, ',');  // time_s
    std::vector<double> q(6);
    for (double& v : q) {
      std::getline(is, cell, ',');
      v = std::stod(cell);
    }
    ASSERT_EQ(referenceCollision(q, boxes), "") << "row " << rows + 1 << ": " << line;
  }
  EXPECT_GT(rows, 100u);
}

}  // namespace
