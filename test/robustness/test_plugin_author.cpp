// What a plugin author with an arm of their own trips over (issue 24, point 9), seen through
// star-kinematics: a planar arm of two joints, its own URDF with <collision> shapes, run by the
// generic KDL plugin with that URDF, as an author's plugin would be.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include "Programs.hpp"

namespace {

using startest::answers;
using startest::kinematics;
using startest::pluginCfg;
using startest::ProgramRun;
using startest::scratch;
using startest::soleError;
using startest::writeFile;
using ::testing::HasSubstr;
using ::testing::Not;

// Two revolute joints about z, 0.3 m and 0.25 m links, standing 0.1 m above the table.
std::string planarUrdf(bool collisionShapes = true) {
  auto shape = [collisionShapes](const std::string& xyz, const std::string& size) {
    return collisionShapes ? "<collision><origin xyz=\"" + xyz + "\"/><geometry><box size=\"" +
                                 size + "\"/></geometry></collision>"
                           : std::string();
  };
  return writeFile(scratch(collisionShapes ? "planar.urdf" : "planar_bare.urdf"),
                   "<?xml version=\"1.0\"?>\n<robot name=\"planar\">\n"
                   "  <link name=\"base_link\">" +
                       shape("0 0 0.05", "0.1 0.1 0.1") +
                       "</link>\n"
                       "  <link name=\"arm1\">" +
                       shape("0.15 0 0.02", "0.3 0.04 0.04") +
                       "</link>\n"
                       "  <link name=\"arm2\">" +
                       shape("0.125 0 0.02", "0.25 0.04 0.04") +
                       "</link>\n"
                       "  <link name=\"tool\"/>\n"
                       "  <joint name=\"shoulder\" type=\"revolute\"><parent link=\"base_link\"/>"
                       "<child link=\"arm1\"/><origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/>"
                       "<limit lower=\"-2.5\" upper=\"2.5\" velocity=\"1\" effort=\"1\"/></joint>\n"
                       "  <joint name=\"elbow\" type=\"revolute\"><parent link=\"arm1\"/>"
                       "<child link=\"arm2\"/><origin xyz=\"0.3 0 0.05\"/><axis xyz=\"0 0 1\"/>"
                       "<limit lower=\"-2.5\" upper=\"2.5\" velocity=\"1\" effort=\"1\"/></joint>\n"
                       "  <joint name=\"tool_joint\" type=\"fixed\"><parent link=\"arm2\"/>"
                       "<child link=\"tool\"/><origin xyz=\"0.25 0 0\"/></joint>\n</robot>\n");
}

std::string planarCfg(bool collisionShapes = true) {
  return pluginCfg("arm_prob3_kinematics", {{"Urdf", planarUrdf(collisionShapes)},
                                            {"TipLink", "tool"},
                                            {"JointAccelerationLimits", "2 2"},
                                            {"JointJerkLimits", "20 20"}});
}

TEST(PluginAuthor, CollisionFollowsTheKinematicsPluginsOwnUrdf) {
  const std::string cfg = planarCfg();
  ProgramRun clear = kinematics({"--cfg", cfg, "check", "0", "0.5"});
  EXPECT_EQ(clear.code, 0) << clear.all();
  EXPECT_EQ(answers(clear).at(0)["colliding"], false) << clear.out;
  // Folded back, the second link lies over the base: its own model says so.
  ProgramRun folded = kinematics({"--cfg", cfg, "check", "0", "2.5"});
  EXPECT_EQ(folded.code, 0) << folded.all();
  EXPECT_THAT(folded.out, Not(HasSubstr("prob3_")));
  // ik of a pose FK gave: found and checked against the planar arm.
  ProgramRun fk = kinematics({"--cfg", cfg, "fk", "0.3", "0.6"});
  ASSERT_EQ(fk.code, 0) << fk.all();
  const auto p = answers(fk).at(0);
  std::vector<std::string> ik{"--cfg", cfg, "ik"};
  for (int i = 0; i < 3; ++i) ik.push_back(std::to_string(p["position"][i].get<double>()));
  for (int i = 0; i < 3; ++i) ik.push_back(std::to_string(p["rpy"][i].get<double>()));
  ik.insert(ik.end(), {"--seed", "0.2", "0.5"});
  ProgramRun solved = kinematics(ik);
  EXPECT_EQ(solved.code, 0) << solved.all();
  EXPECT_TRUE(answers(solved).at(0).contains("clearance")) << solved.out;
}

TEST(PluginAuthor, AMismatchedCollisionModelNamesCollisionCfgAndNoCollision) {
  ProgramRun r = kinematics({"--cfg", planarCfg(), "--collision-cfg",
                             STAR_SOURCE_DIR "/cfg/plugins/fcl_collision.xml", "check", "0", "0"});
  EXPECT_EQ(r.code, 2) << r.all();
  const std::string error = soleError(r);
  EXPECT_THAT(error, HasSubstr("the collision functionality's chain has joints [prob3_joint1"));
  EXPECT_THAT(error, HasSubstr("the kinematics' has [shoulder elbow]"));
  EXPECT_THAT(error, HasSubstr("give --collision-cfg FILE for the collision model of this arm, "
                               "or --no-collision"));
}

TEST(PluginAuthor, NoCollisionChecksNothingAndSaysSo) {
  // The URDF has no <collision> shapes: the collision model cannot be made.
  const std::string bare = planarCfg(false);
  ProgramRun refused = kinematics({"--cfg", bare, "ik", "0.5", "0.1", "0.15", "0", "0", "0.3"});
  EXPECT_EQ(refused.code, 2) << refused.all();
  EXPECT_THAT(soleError(refused), HasSubstr("or --no-collision"));
  std::vector<std::string> ik{"--cfg", bare, "--no-collision", "ik"};
  ProgramRun fk = kinematics({"--cfg", bare, "fk", "0.2", "0.5"});
  ASSERT_EQ(fk.code, 0) << fk.all();
  const auto p = answers(fk).at(0);
  for (int i = 0; i < 3; ++i) ik.push_back(std::to_string(p["position"][i].get<double>()));
  for (int i = 0; i < 3; ++i) ik.push_back(std::to_string(p["rpy"][i].get<double>()));
  ik.insert(ik.end(), {"--seed", "0.1", "0.4"});
  ProgramRun r = kinematics(ik);
  EXPECT_EQ(r.code, 0) << r.all();
  EXPECT_THAT(r.err, HasSubstr("warning: --no-collision: nothing is checked for collisions"));
  EXPECT_TRUE(answers(r).at(0).contains("joints")) << r.out;
  EXPECT_THAT(r.out, Not(HasSubstr("clearance")));
  ProgramRun check = kinematics({"--cfg", bare, "--no-collision", "check", "0", "0"});
  EXPECT_EQ(check.code, 2) << check.all();
  EXPECT_THAT(soleError(check), HasSubstr("check is a collision check: leave out --no-collision"));
}

TEST(PluginAuthor, MessagesAndHelpSayTheJointCountNotSix) {
  ProgramRun r = kinematics({"--cfg", planarCfg(), "fk", "0", "0", "0"});
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_THAT(soleError(r), HasSubstr("fk: 3 joint values for a 2-joint arm"));
  ProgramRun help = kinematics({"fk", "--help"});
  EXPECT_EQ(help.code, 0) << help.all();
  EXPECT_THAT(help.out, HasSubstr("one value per joint"));
  EXPECT_THAT(help.out, Not(HasSubstr("Q1..Q6")));
}

// A URDF named by a plugin cfg (relative) is found beside that cfg, for the kinematics plugin's
// --cfg and for --collision-cfg alike; moved away, it is not found.
TEST(PluginAuthor, AUrdfBesideTheCfgThatNamesItIsFound) {
  const std::string dir = scratch("own");
  mkdir(dir.c_str(), 0755);
  const std::string urdf = dir + "/planar_beside.urdf";
  writeFile(urdf, startest::readFile(planarUrdf()));
  const std::string kin = writeFile(
      dir + "/kin.xml",
      "<functionality plugin=\"arm_prob3_kinematics\">\n  <property "
      "name=\"Urdf\">planar_beside.urdf</property>\n  <property name=\"TipLink\">tool</property>\n"
      "  <property name=\"JointAccelerationLimits\">2 2</property>\n"
      "  <property name=\"JointJerkLimits\">20 20</property>\n</functionality>\n");
  const std::string fcl = writeFile(
      dir + "/fcl.xml",
      "<functionality plugin=\"fcl_collision\">\n  <property "
      "name=\"Urdf\">planar_beside.urdf</property>\n  <property name=\"TipLink\">tool</property>\n"
      "</functionality>\n");
  ProgramRun r = kinematics({"--cfg", kin, "--collision-cfg", fcl, "check", "0", "0.5"});
  EXPECT_EQ(r.code, 0) << r.all();
  EXPECT_EQ(answers(r).at(0)["colliding"], false) << r.out;
  unlink(urdf.c_str());
  ProgramRun gone = kinematics({"--cfg", kin, "--collision-cfg", fcl, "check", "0", "0.5"});
  EXPECT_EQ(gone.code, 2) << gone.all();
  EXPECT_THAT(soleError(gone), HasSubstr("file 'planar_beside.urdf' not found"));
}

// A property given to the component that belongs to one of its activities: the error names the
// path that reaches it; a name that is nowhere gets no such hint.
TEST(PluginAuthor, APropertyOfAnActivityGivenToItsComponentIsPointedTo) {
  const std::string sim = STAR_SOURCE_DIR "/cfg/deployments/prob3_sim.xml";
  ProgramRun r = startest::deploy({sim, "--clock", "simulated", "--set", "ArmDriver.Period=0.005"});
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_THAT(r.err, HasSubstr("unknown property 'Period' of component 'ArmDriver' (known: "
                               "(none)); did you mean ArmDriver.JointControlActivity.Period?"));
  ProgramRun two =
      startest::deploy({sim, "--clock", "simulated", "--set", "ArmDriver.SpinWindow=0"});
  // Only the sporadic one of the two activities has it.
  EXPECT_THAT(two.err, HasSubstr("(known: (none)); did you mean "
                                 "ArmDriver.ToolControlActivity.SpinWindow?"));
  // A plugin's property: the plugins the cfg names are asked.
  ProgramRun plugin =
      startest::deploy({sim, "--clock", "simulated", "--set", "ArmDriver.Padding=0.02"});
  EXPECT_THAT(plugin.err, HasSubstr("did you mean ArmDriver.Collision.Padding?"));
  ProgramRun both = startest::deploy({sim, "--clock", "simulated", "--set", "ArmDriver.Urdf=x"});
  EXPECT_THAT(both.err,
              HasSubstr("did you mean ArmDriver.Kinematics.Urdf or ArmDriver.Collision.Urdf?"));
  ProgramRun none = startest::deploy({sim, "--clock", "simulated", "--set", "ArmDriver.Perio=1"});
  EXPECT_EQ(none.code, 2) << none.all();
  EXPECT_THAT(none.err, HasSubstr("unknown property 'Perio'"));
  EXPECT_THAT(none.err, Not(HasSubstr("did you mean")));
}

}  // namespace
