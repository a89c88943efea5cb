// Collision checks where motions are made: ArmDriver on the simulated clock (DriverRig),
// star-deploy with the shipped deployment, star-kinematics.
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "CollisionFixture.hpp"
#include "DriverRig.hpp"
#include "KinematicsFixture.hpp"

namespace {

using namespace startest;
using star::Transform3D;
using ::testing::HasSubstr;

const std::vector<double> kReady = {0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0};
const Transform3D kUnderTheTable = Transform3D::fromXYZRPY(0.5, 0, -0.15, M_PI, 0, M_PI);
// The tool point 5 mm above the table: the goal itself is clear of it, the padded gripper is not.
const Transform3D kOnTheTable = Transform3D::fromXYZRPY(0.5, 0, 0.005, M_PI, 0, M_PI);
const Transform3D kShippedGoal = Transform3D::fromXYZRPY(0.30, 0.20, 0.25, M_PI, 0, M_PI);

std::string scene(const std::string& obstacles) {
  return "<?xml version=\"1.0\"?>\n<scene>\n  <halfspace name=\"table\" normal=\"0 0 1\"/>\n" +
         obstacles + "</scene>\n";
}
// A box on the shipped line (from the ready pose to the shipped goal), halfway along it.
const char* kCrate = "  <box name=\"crate\" size=\"0.06 0.06 0.06\" xyz=\"0.35 0.1 0.22\"/>\n";

void expectArmStill(DriverRig& rig, const std::vector<double>& before) {
  rig.step(0.5);
  EXPECT_TRUE(rig.setpoints.empty());  // nothing was sent to the motors
  EXPECT_EQ(rig.jointState().positions, before);
  EXPECT_EQ(rig.driver->state(), star::State::Running);  // a refused goal is not a fault
}

TEST(CollisionDriver, GoalsUnderTheTableAreRefusedAndTheArmDoesNotMove) {
  for (auto motion : {ToolMotionCommand::Motion::Linear, ToolMotionCommand::Motion::Joint}) {
    DriverRig rig;
    ASSERT_TRUE(rig.configure().ok());
    ASSERT_TRUE(rig.start().ok());
    const std::vector<double> before = rig.jointState().positions;
    // The goal's tool point inside the table: said before any IK.
    auto under = rig.waitFor(rig.send(kUnderTheTable, motion));
    ASSERT_TRUE(under.has_value());
    EXPECT_EQ(under->state, ArmStatus::State::Error);
    EXPECT_THAT(under->reason, HasSubstr("(0.5, 0, -0.15) m is under the table 'table'"));
    // Above it, the collision check of the motion refuses it.
    auto r = rig.waitFor(rig.send(kOnTheTable, motion));
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->state, ArmStatus::State::Error);
    EXPECT_THAT(r->reason, HasSubstr("collision"));
    EXPECT_THAT(r->reason, HasSubstr("scene:table"));
    if (motion == ToolMotionCommand::Motion::Linear) {
      EXPECT_THAT(r->reason, HasSubstr("prob3_flange"));
      EXPECT_THAT(r->reason, HasSubstr("waypoint"));
      EXPECT_THAT(r->reason, HasSubstr("% of the path"));
    } else {
      EXPECT_THAT(r->reason, HasSubstr("in-limit joint solutions of the goal collides"));
    }
    expectArmStill(rig, before);
  }
}

TEST(CollisionDriver, ALineThroughAConfiguredBoxIsRefusedAndReachedWithoutIt) {
  const std::string crate = writeFile("crate_scene.xml", scene(kCrate));
  {
    DriverRig rig;
    ASSERT_TRUE(rig.configure({"ArmDriver.Collision.Scene=" + crate}).ok());
    ASSERT_TRUE(rig.start().ok());
    const std::vector<double> before = rig.jointState().positions;
    auto r = rig.waitFor(rig.send(kShippedGoal));
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->state, ArmStatus::State::Error);
    EXPECT_THAT(r->reason, HasSubstr("scene:crate"));
    EXPECT_THAT(r->reason, HasSubstr("waypoint"));
    expectArmStill(rig, before);
  }
  DriverRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  auto r = rig.waitFor(rig.send(kShippedGoal));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->state, ArmStatus::State::Done) << r->reason;
}

// A JOINT motion takes the nearest in-limit branch whose motion is clear: a small box on the
// way of the near (shoulder-front) branch sends the arm over the back (the closed form
// enumerates both branches).
TEST(CollisionDriver, AJointMotionTakesTheNearestBranchWhoseMotionIsClear) {
  const Transform3D target = Transform3D::fromXYZRPY(0.3, 0.1, 0.3, M_PI, 0, M_PI);
  const std::string box =
      writeFile("branch_scene.xml", scene("  <box name=\"block\" size=\"0.04 0.04 0.04\" "
                                          "xyz=\"0.33 0.05 0.25\"/>\n"));
  auto finalJ1 = [&](const std::vector<std::string>& sets, const std::string& deployment) {
    DriverRig rig;
    EXPECT_TRUE(rig.configureFromDeployment(deployment, sets).ok());
    EXPECT_TRUE(rig.start().ok());
    auto r = rig.waitFor(rig.send(target, ToolMotionCommand::Motion::Joint));
    EXPECT_TRUE(r.has_value());
    return r ? *r : ArmStatus{};
  };
  const ArmStatus open = finalJ1({}, "prob3_sim_analytic.xml");
  ASSERT_EQ(open.state, ArmStatus::State::Done) << open.reason;
  EXPECT_NEAR(open.joints[0], 0.322, 0.01);  // the near branch
  const ArmStatus blocked = finalJ1({"ArmDriver.Collision.Scene=" + box}, "prob3_sim_analytic.xml");
  ASSERT_EQ(blocked.state, ArmStatus::State::Done) << blocked.reason;
  EXPECT_NEAR(blocked.joints[0], 0.322 - M_PI, 0.01);  // over the back
}

// The arm starts with its fingers in a crate: the way up and out runs (every setpoint of it
// too), the way deeper is refused.
TEST(CollisionDriver, FromAStartInCollisionOnlyTheWayOutRuns) {
  const std::string crate =
      writeFile("start_crate.xml",
                scene("  <box name=\"crate\" size=\"0.1 0.1 0.1\" xyz=\"0.395 0 0.2\"/>\n"));
  DriverRig rig;
  ASSERT_TRUE(rig.configure({"ArmDriver.Collision.Scene=" + crate}).ok());
  ASSERT_TRUE(rig.start().ok());
  const std::vector<double> before = rig.jointState().positions;
  // Down through the crate (the tool point below it, the gripper deeper in it).
  auto deeper = rig.waitFor(rig.send(Transform3D::fromXYZRPY(0.395, 0, 0.14, M_PI, 0, M_PI)));
  ASSERT_TRUE(deeper.has_value());
  EXPECT_EQ(deeper->state, ArmStatus::State::Error);
  EXPECT_THAT(deeper->reason, HasSubstr("the start is in collision"));
  EXPECT_THAT(deeper->reason, HasSubstr("does not move them apart"));
  EXPECT_TRUE(rig.setpoints.empty());
  EXPECT_EQ(rig.jointState().positions, before);
  auto out = rig.waitFor(rig.send(Transform3D::fromXYZRPY(0.395, 0, 0.3, M_PI, 0, M_PI)));
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(out->state, ArmStatus::State::Done) << out->reason;
  EXPECT_FALSE(rig.setpoints.empty());
  // Out of it, going back in is refused.
  auto back = rig.waitFor(rig.send(Transform3D::fromXYZRPY(0.395, 0, 0.214, M_PI, 0, M_PI)));
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->state, ArmStatus::State::Error);
  // The goal's tool point is in the crate: said before any IK.
  EXPECT_THAT(back->reason, HasSubstr("inside the box 'crate'"));
  EXPECT_EQ(rig.driver->state(), star::State::Running);
}

TEST(CollisionDriver, ATrajectoryPublishedDirectlyThatCollidesIsRefused) {
  DriverRig rig;
  ASSERT_TRUE(rig.configure().ok());
  star::VPublisher<star::manipulation_msgs::JointTrajectory> out{"test_trajectory"};
  out.bind("joint_trajectory", "inprocess");
  out.setPath("test.trajectory");
  ASSERT_TRUE(rig.runtime.inProcess().connect(out).ok());
  ASSERT_TRUE(rig.start().ok());
  const std::vector<double> before = rig.jointState().positions;
  // From where the arm is, joint 3 folds the gripper down through the table, within limits and
  // speeds (as another process could send it over ROS).
  star::manipulation_msgs::JointTrajectory t;
  t.command_id = 77;
  t.joint_names = {"prob3_joint1", "prob3_joint2", "prob3_joint3",
                   "prob3_joint4", "prob3_joint5", "prob3_joint6"};
  for (int i = 0; i <= 100; ++i) {
    std::vector<double> q = before;
    q[1] = before[1] + 0.8 * i / 100.0;
    t.points.push_back({q, std::vector<double>(6, 0.0), 0.02 * i});
  }
  out.write(t);
  rig.step(0.2);
  bool refused = false;
  for (const ArmStatus& s : rig.statuses)
    if (s.command_id == 77 && s.state == ArmStatus::State::Error) {
      refused = true;
      EXPECT_THAT(s.reason, HasSubstr("trajectory rejected: collision"));
      EXPECT_THAT(s.reason, HasSubstr("scene:table"));
      EXPECT_THAT(s.reason, HasSubstr("waypoint"));
    }
  EXPECT_TRUE(refused);
  expectArmStill(rig, before);
  rig.runtime.inProcess().disconnect(out);
}

TEST(CollisionDriver, AReloadPicksUpAChangedSceneFile) {
  const std::string file = writeFile("reload_scene.xml", scene(""));
  const std::vector<std::string> sets = {"ArmDriver.Collision.Scene=" + file};
  DriverRig rig;
  ASSERT_TRUE(rig.configure(sets).ok());
  ASSERT_TRUE(rig.start().ok());
  // The same cfg and overrides, the scene file's contents changed: what SIGHUP does.
  std::ofstream(file) << scene(kCrate);
  auto cfg = star::parseComponentConfig(STAR_SOURCE_DIR "/cfg/ArmDriver.xml");
  ASSERT_TRUE(cfg.ok());
  std::vector<star::Override> overrides{star::parseOverride(sets[0]).value()};
  std::vector<std::string> needRestart;
  const star::Status s = rig.driver->reconfigure(cfg.value(), overrides, needRestart);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(needRestart.empty());
  rig.step(0.05);  // each activity installs its new object between two updateHook() calls
  auto r = rig.waitFor(rig.send(kShippedGoal));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->state, ArmStatus::State::Error);
  EXPECT_THAT(r->reason, HasSubstr("scene:crate"));
  // And back.
  std::ofstream(file) << scene("");
  ASSERT_TRUE(rig.driver->reconfigure(cfg.value(), overrides, needRestart).ok());
  rig.step(0.05);
  auto again = rig.waitFor(rig.send(kShippedGoal));
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->state, ArmStatus::State::Done) << again->reason;
}

TEST(CollisionDriver, AMismatchedCollisionChainStopsTheDriverAtConfigure) {
  DriverRig rig;
  const star::Status s = rig.configure({"ArmDriver.Collision.BaseLink=prob3_link1"});
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("functionality Collision"));
  EXPECT_THAT(s.message(), HasSubstr("prob3_joint1"));
}

struct ToolRun {
  int code = -1;
  std::string out;
};
ToolRun run(const std::string& command) {
  ToolRun r;
  FILE* p =
      popen(("env STAR_PLUGIN_PATH=" STAR_BUILD_LIB_DIR " " + command + " 2>&1").c_str(), "r");
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}
nlohmann::json lastJsonLine(const std::string& out) {
  const size_t at = out.rfind("\n{");
  return nlohmann::json::parse(out.substr(at == std::string::npos ? 0 : at + 1));
}

TEST(CollisionDeploy, TheMainJobRefusesAGoalUnderTheTableWithTheArmStill) {
  const ToolRun r = run(STAR_BIN_DIR "/star-deploy " STAR_SOURCE_DIR
                                     "/cfg/deployments/prob3_sim.xml --clock simulated --set "
                                     "ToolInput.ToolEnd='0.5 0 -0.15 3.14159265 0 3.14159265'");
  EXPECT_NE(r.code, 0) << r.out;
  const auto j = lastJsonLine(r.out);
  EXPECT_EQ(j["goal_reached"], false) << r.out;
  EXPECT_THAT(j["error"].get<std::string>(), HasSubstr("under the table 'table'"));
  const auto joints = j["final_joints"].get<std::vector<double>>();
  ASSERT_EQ(joints.size(), 6u);
  for (size_t i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(joints[i], kReady[i]);
}

TEST(CollisionDeploy, ShippedSimulatedDeploymentsStillReachTheirGoals) {
  for (const char* d : {"prob3_sim.xml", "prob3_sim_analytic.xml"}) {
    const ToolRun r = run(STAR_BIN_DIR "/star-deploy " STAR_SOURCE_DIR "/cfg/deployments/" +
                          std::string(d) + " --clock simulated");
    EXPECT_EQ(r.code, 0) << d << "\n" << r.out;
    EXPECT_EQ(lastJsonLine(r.out)["goal_reached"], true) << d;
  }
}

TEST(CollisionTool, CheckLineAndIkReportCollisions) {
  // Its answers only: run() mixes stderr in, where the plugins log from --log-level on.
  const std::string tool = STAR_BIN_DIR "/star-kinematics --log-level warn ";
  ToolRun r = run(tool + "check 0 0.3 1.3 0 1.5415927 0");
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["colliding"], false);
  EXPECT_GT(j["clearance"].get<double>(), 0.005);
  r = run(tool + "check 0 0 1.99 0 1.99 0");
  ASSERT_EQ(r.code, 0) << r.out;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["colliding"], true);
  EXPECT_EQ(j["pair"].size(), 2u);
  r = run(tool + "line --from 0 0.3 1.3 0 1.5415927 0 --to 0.5 0 -0.15 3.14159265 0 3.14159265");
  EXPECT_EQ(r.code, 1) << r.out;
  j = nlohmann::json::parse(r.out);
  EXPECT_THAT(j["error"].get<std::string>(), HasSubstr("collision: prob3_flange and scene:table"));
  EXPECT_GT(j["waypoint"].get<int>(), 1);
  r = run(tool + "line --from 0 0.3 1.3 0 1.5415927 0 --to 0.30 0.20 0.25 3.14159265 0 3.14159265");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(nlohmann::json::parse(r.out)["min_clearance_m"].get<double>(), 0.005);
  const std::string crate = writeFile("tool_crate.xml", scene(kCrate));
  r = run(tool + "--scene " + crate +
          " line --from 0 0.3 1.3 0 1.5415927 0 --to 0.30 0.20 0.25 3.14159265 0 3.14159265");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("scene:crate"));
  r = run(tool +
          "--plugin arm_prob3_analytic_kinematics ik --all 0.4 0 0.2 3.14159265 0 3.14159265");
  ASSERT_EQ(r.code, 0) << r.out;
  j = nlohmann::json::parse(r.out);
  ASSERT_GE(j["solutions"].size(), 1u);
  for (const auto& s : j["solutions"]) EXPECT_TRUE(s.contains("colliding"));
  // The fingertips 5 mm above the table: inside the 10 mm padding, refused with the reason.
  r = run(tool + "--plugin arm_prob3_analytic_kinematics ik 0.4 0 0.005 3.14159265 0 3.14159265");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("collision"));
}

}  // namespace
