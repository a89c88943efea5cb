// Goals through star-deploy on the simulated clock (issue 24, point 11): a goal the tool is
// already at is reached at once, wherever it comes in the list; a goal under the table or inside
// an obstacle is refused naming the obstacle, before any IK is tried.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "Programs.hpp"

namespace {

using startest::deploy;
using startest::kGoal;
using startest::kinematics;
using startest::kReady;
using startest::ProgramRun;
using startest::words;
using ::testing::HasSubstr;
using ::testing::Not;
using json = nlohmann::json;

const std::string kSim = STAR_SOURCE_DIR "/cfg/deployments/prob3_sim.xml";

// The result line: the last line of stdout.
json result(const ProgramRun& r) {
  const std::vector<std::string> l = startest::lines(r.out);
  if (l.empty()) return json::object();
  return json::parse(l.back(), nullptr, false);
}

// A run refused by the driver: nothing was sent to the arm.
void expectNoMotion(const ProgramRun& r) {
  EXPECT_THAT(r.all(), Not(HasSubstr("waypoint"))) << r.all();
  EXPECT_EQ(result(r).value("motions_done", -1), 0) << r.out;
  EXPECT_EQ(result(r).value("goals_reached", -1), 0) << r.out;
}

ProgramRun goals(const std::string& toolEnd, const std::string& motion = "LINEAR") {
  return deploy({kSim, "--clock", "simulated", "--set", "ToolInput.ToolEnd=" + toolEnd, "--set",
                 "ToolInput.MotionType=" + motion});
}

// The tool pose of the driver's start (its InitialJointPositions, the ready pose), moved by dx
// along x, at full precision.
std::string startPose(double dx = 0) {
  std::vector<std::string> args{"fk"};
  for (const auto& w : words(kReady)) args.push_back(w);
  const json fk = json::parse(kinematics(args).out);
  std::ostringstream os;
  os << std::setprecision(17) << fk["position"][0].get<double>() + dx << " "
     << fk["position"][1].get<double>() << " " << fk["position"][2].get<double>();
  for (int i = 0; i < 3; ++i) os << " " << fk["rpy"][i].get<double>();
  return os.str();
}

TEST(GoalAlreadyReached, TwentyIdenticalGoalsAreEachReached) {
  std::string toolEnd = kGoal;
  for (int i = 1; i < 20; ++i) toolEnd += "; " + kGoal;
  ProgramRun r = goals(toolEnd);
  EXPECT_EQ(r.code, 0) << r.all();
  const json res = result(r);
  EXPECT_EQ(res.value("goals_reached", -1), 20) << r.out;
  EXPECT_EQ(res.value("result", ""), "done");
  // The first moves; the others are answered at once, without a motion.
  EXPECT_EQ(res.value("motions_done", -1), 1) << r.out;
  EXPECT_THAT(r.err, HasSubstr("command 20: the tool is already at the target"));
  EXPECT_THAT(r.all(), Not(HasSubstr("no motion to make")));
}

TEST(GoalAlreadyReached, TheStartPoseIsReachedWithoutMoving) {
  for (const std::string motion : {"LINEAR", "JOINT"}) {
    ProgramRun r = goals(startPose(), motion);
    EXPECT_EQ(r.code, 0) << motion << "\n" << r.all();
    const json res = result(r);
    EXPECT_EQ(res.value("goals_reached", -1), 1) << r.out;
    EXPECT_EQ(res.value("motions_done", -1), 0) << r.out;
    EXPECT_THAT(r.err, HasSubstr("command 1: the tool is already at the target"));
  }
}

// AtTargetPositionTolerance (1e-4 m): just inside, nothing moves; just outside, a motion.
TEST(GoalAlreadyReached, TheToleranceIsExactAtItsEdge) {
  ProgramRun inside = goals(startPose(0.99e-4));
  EXPECT_EQ(inside.code, 0) << inside.all();
  EXPECT_EQ(result(inside).value("motions_done", -1), 0) << inside.out;
  ProgramRun outside = goals(startPose(1.01e-4));
  EXPECT_EQ(outside.code, 0) << outside.all();
  EXPECT_EQ(result(outside).value("motions_done", -1), 1) << outside.out;
  EXPECT_THAT(outside.err, Not(HasSubstr("already at the target")));
}

TEST(GoalInsideAnObstacle, UnderTheTableIsSaidBeforeAnyIk) {
  for (const std::string motion : {"LINEAR", "JOINT"}) {
    ProgramRun r = goals("0.30 0.20 -0.05 3.14159265 0 3.14159265", motion);
    EXPECT_EQ(r.code, 1) << motion << "\n" << r.all();
    EXPECT_THAT(r.all(), HasSubstr("(0.3, 0.2, -0.05) m is under the table 'table'")) << motion;
    EXPECT_THAT(r.all(), Not(HasSubstr("did not converge")));
    expectNoMotion(r);
  }
  // At the surface's edge: a micrometre below is under it, a micrometre above is not (the
  // padded tool then touches the table, which the collision check says in its own words).
  ProgramRun below = goals("0.30 0.20 -1e-6 3.14159265 0 3.14159265");
  EXPECT_THAT(below.all(), HasSubstr("under the table 'table' (the scene's half-space, 1e-06 m"));
  ProgramRun above = goals("0.30 0.20 1e-6 3.14159265 0 3.14159265");
  EXPECT_EQ(above.code, 1) << above.all();
  EXPECT_THAT(above.all(), Not(HasSubstr("under the table")));
}

// star-kinematics ik says so too, when IK finds nothing for such a goal.
TEST(GoalInsideAnObstacle, StarKinematicsIkNamesTheTable) {
  ProgramRun r = kinematics({"ik", "0.3", "0.2", "-0.05", "3.14159265", "0", "3.14159265"});
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_THAT(r.out,
              HasSubstr("the goal's tool point (0.3, 0.2, -0.05) m is under the table 'table'"));
}

TEST(GoalInsideAnObstacle, InsideABoxOfTheSceneNamesIt) {
  const std::string scene = startest::writeFile(
      startest::scratch("crate.xml"),
      "<scene>\n  <halfspace name=\"table\" normal=\"0 0 1\" offset=\"0\"/>\n"
      "  <box name=\"crate\" size=\"0.1 0.1 0.1\" xyz=\"0.3 0.2 0.3\" rpy=\"0 0 0.7\"/>\n"
      "</scene>\n");
  ProgramRun r =
      deploy({kSim, "--clock", "simulated", "--set", "ArmDriver.Collision.Scene=" + scene, "--set",
              "ToolInput.ToolEnd=0.30 0.20 0.32 3.14159265 0 3.14159265"});
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_THAT(r.all(), HasSubstr("is inside the box 'crate' of the scene"));
  expectNoMotion(r);
}

}  // namespace
