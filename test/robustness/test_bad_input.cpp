// Bad input through the real programs (issue 11): each case checks the exit code, that the
// message names the bad thing, and for star-deploy that nothing moved (no trajectory was
// started: no "waypoint" progress, no goal reached).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "ChildProcess.hpp"
#include "Programs.hpp"
#include "RealBinaries.hpp"

namespace {

using startest::lines;
using startest::ProgramRun;
using startest::readFile;
using startest::runProgram;
using startest::scratch;
using startest::writeFile;
using ::testing::HasSubstr;
using ::testing::Not;
using json = nlohmann::json;
using startest::answers;
using startest::deploy;
using startest::expectNothingMoved;
using startest::kGoal;
using startest::kinematics;
using startest::kPlugins;
using startest::kReady;
using startest::pluginCfg;
using startest::prob3Urdf;
using startest::replaced;
using startest::soleError;
using startest::words;

// prob3.urdf with a fixed joint from tcp_link back to prob3_link2: urdfdom accepts it, and
// kdl_parser recursed without end on it (a segfault).
std::string loopUrdf() {
  return writeFile(scratch("loop.urdf"),
                   replaced(prob3Urdf(), "</robot>",
                            "  <joint name=\"loop_joint\" type=\"fixed\">\n"
                            "    <parent link=\"tcp_link\"/>\n"
                            "    <child link=\"prob3_link2\"/>\n  </joint>\n</robot>"));
}

// ---- 1 and 15: broken URDFs and chains are cfg errors, in both plugins and in star-deploy.

struct UrdfCase {
  std::string what, file, base = "base_link", tip = "tcp_link";
  std::vector<std::string> expected;
};

std::vector<UrdfCase> urdfCases() {
  const std::string good = prob3Urdf();
  const std::string twoParents =
      replaced(good, "</robot>",
               "  <joint name=\"second_parent\" type=\"fixed\">\n    <parent link=\"base_link\"/>\n"
               "    <child link=\"prob3_link4\"/>\n  </joint>\n</robot>");
  const std::string selfLoop =
      replaced(good, "</robot>",
               "  <joint name=\"self\" type=\"fixed\">\n    <parent link=\"prob3_link3\"/>\n"
               "    <child link=\"prob3_link3\"/>\n  </joint>\n</robot>");
  return {
      {"loop",
       loopUrdf(),
       "base_link",
       "tcp_link",
       {"link 'prob3_link2' is the child of two joints", "loop_joint"}},
      {"two parents",
       writeFile(scratch("two_parents.urdf"), twoParents),
       "base_link",
       "tcp_link",
       {"'prob3_link4' is the child of two joints", "second_parent"}},
      {"self loop",
       writeFile(scratch("self_loop.urdf"), selfLoop),
       "base_link",
       "tcp_link",
       {"joint 'self' has link 'prob3_link3' as both its parent and its child"}},
      {"swapped links",
       STAR_SOURCE_DIR "/urdf/prob3.urdf",
       "tcp_link",
       "base_link",
       {"TipLink 'base_link'", "BaseLink 'tcp_link'", "swapped"}},
      {"missing tip",
       STAR_SOURCE_DIR "/urdf/prob3.urdf",
       "base_link",
       "hand",
       {"no link 'hand'", "TipLink"}},
      {"prismatic",
       writeFile(scratch("prismatic.urdf"),
                 replaced(good, "<joint name=\"prob3_joint3\" type=\"revolute\">",
                          "<joint name=\"prob3_joint3\" type=\"prismatic\">")),
       "base_link",
       "tcp_link",
       {"'prob3_joint3' is prismatic"}},
      {"mimic",
       writeFile(scratch("mimic.urdf"),
                 replaced(good, "<axis xyz=\"0 1 0\"/>\n    <limit lower=\"-1.99927\"",
                          "<axis xyz=\"0 1 0\"/>\n    <mimic joint=\"prob3_joint2\"/>\n"
                          "    <limit lower=\"-1.99927\"")),
       "base_link",
       "tcp_link",
       {"joint 'prob3_joint3' mimics joint 'prob3_joint2'"}},
      {"absurd origin",
       writeFile(scratch("far.urdf"), replaced(good, "xyz=\"0 0 0.29\"", "xyz=\"0 0 1e308\"")),
       "base_link",
       "tcp_link",
       {"'prob3_joint3'", "<origin xyz>", "not an arm"}},
  };
}

TEST(BrokenUrdf, StarKinematicsRefusesEachWithBothPlugins) {
  for (const UrdfCase& c : urdfCases()) {
    for (const char* plugin : kPlugins) {
      const std::string cfg =
          pluginCfg(plugin, {{"Urdf", c.file}, {"BaseLink", c.base}, {"TipLink", c.tip}});
      ProgramRun r =
          kinematics({"--plugin", plugin, "--cfg", cfg, "fk", "0", "0", "0", "0", "0", "0"});
      EXPECT_EQ(r.code, 2) << c.what << " " << plugin << "\n" << r.all();
      const std::string error = soleError(r);
      for (const std::string& e : c.expected) EXPECT_THAT(error, HasSubstr(e)) << c.what;
      if (c.what != "swapped links" && c.what != "missing tip") {
        EXPECT_THAT(error, HasSubstr(c.file)) << c.what;
      }
    }
  }
}

TEST(BrokenUrdf, StarDeployRefusesEachBeforeAnythingMoves) {
  for (const UrdfCase& c : urdfCases()) {
    ProgramRun r = deploy({STAR_SOURCE_DIR "/cfg/deployments/prob3_sim.xml", "--clock", "simulated",
                           "--set", "ArmDriver.Kinematics.Urdf=" + c.file, "--set",
                           "ArmDriver.Kinematics.BaseLink=" + c.base, "--set",
                           "ArmDriver.Kinematics.TipLink=" + c.tip});
    EXPECT_EQ(r.code, 2) << c.what << "\n" << r.all();
    for (const std::string& e : c.expected) EXPECT_THAT(r.all(), HasSubstr(e)) << c.what;
    expectNothingMoved(r);
  }
}

// A SIGHUP reload that brings in a URDF with a loop is refused with the reason; the run goes
// on with the plugin it had and reaches its goal.
TEST(BrokenUrdf, SighupReloadOfALoopIsRefusedAndTheRunGoesOn) {
  const std::string kinematicsCfg =
      pluginCfg("arm_prob3_kinematics", {{"Urdf", STAR_SOURCE_DIR "/urdf/prob3.urdf"}});
  const std::string driverCfg =
      writeFile(scratch("ArmDriver.xml"), replaced(readFile(STAR_SOURCE_DIR "/cfg/ArmDriver.xml"),
                                                   "cfg=\"plugins/arm_prob3_kinematics.xml\"",
                                                   "cfg=\"" + kinematicsCfg + "\""));
  const std::string deployment = writeFile(
      scratch("deployment.xml"),
      "<deployment name=\"reload_loop\">\n"
      "  <component name=\"ArmDriver\" library=\"arm_driver\" cfg=\"" +
          driverCfg +
          "\"/>\n"
          "  <component name=\"ToolInput\" library=\"tool_input\" cfg=\"ToolInput.xml\"/>\n"
          "</deployment>\n");
  const std::string loop = loopUrdf();
  std::string command = "exec env";
  for (const auto& [k, v] : startest::starEnvironment()) command += " " + k + "=" + *v;
  // A short, slow line (60 mm at 20 mm/s, about 3 s): the reload lands mid-motion, and the
  // joints move so little per period that a late cycle on a loaded machine cannot make a
  // setpoint step exceed a speed limit (issue 11 item 14, not this test's subject).
  command += std::string(" ") + STAR_DEPLOY_BIN + " " + deployment +
             " --set 'ToolInput.ToolEnd=0.3951 0.06 0.2140 3.14159265 0 3.14159265'" +
             " --set ArmDriver.Kinematics.MaxToolSpeed=0.02";
  startest::ChildProcess run({"/bin/sh", "-c", command}, scratch("run.log"));
  ASSERT_TRUE(run.waitForOutput("waypoint", std::chrono::seconds(60))) << run.output();
  writeFile(kinematicsCfg,
            replaced(readFile(kinematicsCfg), STAR_SOURCE_DIR "/urdf/prob3.urdf", loop));
  ASSERT_EQ(kill(run.pid(), SIGHUP), 0);
  EXPECT_TRUE(run.waitForOutput("reload refused", std::chrono::seconds(60))) << run.output();
  const int code = run.wait(std::chrono::seconds(120));
  const std::string out = run.output();
  EXPECT_EQ(code, 0) << out;
  EXPECT_THAT(out, HasSubstr("reload refused, the deployment runs on unchanged"));
  EXPECT_THAT(out, HasSubstr("link 'prob3_link2' is the child of two joints"));
  EXPECT_THAT(out, HasSubstr(loop));
  EXPECT_THAT(out, HasSubstr("\"goal_reached\":true"));
  // Mid-motion: progress went on after the refusal.
  const size_t refused = out.find("reload refused");
  ASSERT_NE(refused, std::string::npos);
  EXPECT_NE(out.find("waypoint", refused), std::string::npos) << out;
}

// ---- 2: invalid UTF-8 anywhere in star-kinematics' input: every error prints, as JSON.

TEST(InvalidUtf8, StarKinematicsAnswersEveryErrorInValidJson) {
  const std::string bad = "0.\xff\xfe";
  struct Case {
    std::vector<std::string> args;
    std::string stdinText, expected;
    int code;
    bool replaced = true;  // the answer quotes the bad bytes
  };
  const std::vector<Case> cases = {
      {{"fk", "0", bad, "0", "0", "0", "0"}, "", "is not a finite number", 2},
      {{"ik", "0.3", "0.2", bad, "3.14", "0", "3.14"}, "", "is not a finite number", 2},
      {{"--cfg",
        "/nonexistent/\xc3\x28"
        ".xml",
        "fk", "0", "0", "0", "0", "0", "0"},
       "",
       "/nonexistent/",
       2},
      {{"--plugin", "no\xffsuch", "fk", "0", "0", "0", "0", "0", "0"}, "", "plugin", 2},
      {{"fk", "-"}, "0 0 0 0 0 " + bad + "\n", "is not a finite number", 1},
      {{"ik", "-"}, "\xff\n", "is not a finite number", 1},
      {{"ik", "0.3", "0.2", "0.25", "3.14", "0", "3.14", "--seed", bad}, "", "--seed: ", 2},
      {{"fr\xffob"}, "", "usage", 2, false},
  };
  for (const Case& c : cases) {
    ProgramRun r = kinematics(c.args, c.stdinText);
    EXPECT_EQ(r.code, c.code) << c.args[0] << "\n" << r.all();
    EXPECT_THAT(soleError(r), HasSubstr(c.expected)) << c.args[0];
    if (c.replaced) {
      EXPECT_THAT(r.out, HasSubstr("\xEF\xBF\xBD")) << "the bad bytes are shown as U+FFFD";
    }
  }
}

// ---- 3: a truncated or corrupted plugin library is refused before dlopen (it was SIGBUS).

TEST(DamagedPluginLibrary, IsRefusedWithItsPathByEveryProgram) {
  const std::string dir = scratch("plugins");
  mkdir(dir.c_str(), 0755);
  const std::string lib = dir + "/libarm_prob3_kinematics.so";
  const std::string good = readFile(STAR_BUILD_LIB_DIR "/libarm_prob3_kinematics.so");
  ASSERT_GT(good.size(), 4000u);
  const std::string path = dir + ":" + STAR_BUILD_LIB_DIR;  // the damaged copy first
  for (const std::string& bytes : {good.substr(0, 4000), good.substr(0, good.size() / 2),
                                   std::string("\x7f"
                                               "ELF") +
                                       std::string(60, '\0')}) {
    writeFile(lib, bytes);
    ProgramRun k = runProgram({STAR_KINEMATICS_BIN, "fk", "0", "0", "0", "0", "0", "0"},
                              {{"STAR_PLUGIN_PATH", path}});
    EXPECT_EQ(k.code, 2) << k.all();
    const std::string error = soleError(k);
    EXPECT_THAT(error, HasSubstr(lib));
    EXPECT_THAT(error, HasSubstr("before loading it"));
    ProgramRun d =
        deploy({STAR_SOURCE_DIR "/cfg/deployments/prob3_sim.xml", "--clock", "simulated"},
               {{"STAR_PLUGIN_PATH", path}});
    EXPECT_EQ(d.code, 2) << d.all();
    EXPECT_THAT(d.all(), HasSubstr(lib));
    EXPECT_THAT(d.all(), HasSubstr("before loading it"));
    expectNothingMoved(d);
  }
}

// ---- 4: a malformed master URI is named (roscpp ended the process with SIGTRAP).

TEST(MalformedMasterUri, StarDeployNamesThePropertyOrTheVariable) {
  const std::string rosSim = STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_sim.xml";
  for (const std::string uri : {"not-a-uri", "http://localhost", "http://localhost:0",
                                "http://localhost:99999", "http://:11311", "localhost:11311"}) {
    ProgramRun p = deploy({rosSim, "--set", "ArmDriver.ArmInterface.MasterUri=" + uri});
    EXPECT_EQ(p.code, 2) << uri << "\n" << p.all();
    EXPECT_THAT(p.all(), HasSubstr("MasterUri")) << uri;
    EXPECT_THAT(p.all(), HasSubstr(uri)) << uri;
    expectNothingMoved(p);
    ProgramRun e = deploy({rosSim}, {{"ROS_MASTER_URI", uri}});
    EXPECT_EQ(e.code, 2) << uri << "\n" << e.all();
    EXPECT_THAT(e.all(), HasSubstr("ROS_MASTER_URI")) << uri;
    expectNothingMoved(e);
  }
  // The ROS transport (the two-process deployment's input side), bad and unset.
  const std::string rosInput = STAR_SOURCE_DIR "/cfg/deployments/prob3_ros_input.xml";
  ProgramRun t = deploy({rosInput}, {{"ROS_MASTER_URI", std::string("garbage")}});
  EXPECT_EQ(t.code, 2) << t.all();
  EXPECT_THAT(t.all(), HasSubstr("ros transport: environment variable ROS_MASTER_URI"));
  ProgramRun u = deploy({rosInput}, {{"ROS_MASTER_URI", std::nullopt}});
  EXPECT_EQ(u.code, 2) << u.all();
  EXPECT_THAT(u.all(), HasSubstr("needs the environment variable ROS_MASTER_URI"));
}

TEST(MalformedMasterUri, MypSimNodeNamesTheVariableOrTheArgument) {
  ProgramRun e = runProgram({MYP_SIM_NODE_BIN}, {{"ROS_MASTER_URI", std::string("garbage")}});
  EXPECT_EQ(e.code, 2) << e.all();
  EXPECT_THAT(e.err, HasSubstr("environment variable ROS_MASTER_URI: 'garbage'"));
  ProgramRun a = runProgram({MYP_SIM_NODE_BIN, "__master:=http://x:0"});
  EXPECT_EQ(a.code, 2) << a.all();
  EXPECT_THAT(a.err, HasSubstr("argument __master: 'http://x:0'"));
  ProgramRun u = runProgram({MYP_SIM_NODE_BIN}, {{"ROS_MASTER_URI", std::nullopt}});
  EXPECT_EQ(u.code, 2) << u.all();
  EXPECT_THAT(u.err, HasSubstr("ROS_MASTER_URI"));
}

// ---- 7: a --csv that cannot be written is one error, checked before the line is planned.

TEST(StarKinematicsLine, UnwritableCsvIsTheOnlyAnswer) {
  std::vector<std::string> args{"line", "--from"};
  for (const auto& w : words(kReady)) args.push_back(w);
  args.push_back("--to");
  for (const auto& w : words(kGoal)) args.push_back(w);
  args.push_back("--csv");
  args.push_back("/nonexistent/dir/out.csv");
  ProgramRun r = kinematics(args);
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_THAT(soleError(r), HasSubstr("--csv: cannot write /nonexistent/dir/out.csv"));
  EXPECT_THAT(r.out, Not(HasSubstr("\"ok\":true")));
}

// ---- 8: FK outside the limits still answers, and says so.

TEST(StarKinematicsFk, JointsOutsideTheLimitsAreReported) {
  for (const char* plugin : kPlugins) {
    ProgramRun r = kinematics({"--plugin", plugin, "fk", "0", "3.0", "1.3", "0", "1.5", "0"});
    EXPECT_EQ(r.code, 0) << r.all();
    const std::vector<json> a = answers(r);
    ASSERT_EQ(a.size(), 1u);
    EXPECT_TRUE(a[0].contains("position"));
    EXPECT_FALSE(a[0]["within_limits"].get<bool>());
    ASSERT_EQ(a[0]["outside_limits"].size(), 1u);
    EXPECT_EQ(a[0]["outside_limits"][0]["joint"], "prob3_joint2");
    EXPECT_DOUBLE_EQ(a[0]["outside_limits"][0]["value"].get<double>(), 3.0);
    EXPECT_DOUBLE_EQ(a[0]["outside_limits"][0]["upper"].get<double>(), 1.91148);
    EXPECT_THAT(r.err, HasSubstr("warning: joints outside their limits: prob3_joint2 = 3"));

    ProgramRun deg = kinematics({"--plugin", plugin, "fk", "0", "17", "74", "0", "88", "0"});
    EXPECT_EQ(deg.code, 0) << deg.all();
    const std::vector<json> d = answers(deg);
    ASSERT_EQ(d.size(), 1u);
    EXPECT_EQ(d[0]["outside_limits"].size(), 3u);
    EXPECT_THAT(deg.err, HasSubstr("degrees given where radians are expected?"));

    ProgramRun in = kinematics({"--plugin", plugin, "fk", "0", "0", "0", "0", "0", "0"});
    EXPECT_TRUE(answers(in).at(0)["within_limits"].get<bool>());
    EXPECT_THAT(in.err, Not(HasSubstr("warning")));

    ProgramRun batch =
        kinematics({"--plugin", plugin, "fk", "-"}, "0 0 0 0 0 0\n0 3.0 1.3 0 1.5 0\n");
    const std::vector<json> b = answers(batch);
    ASSERT_EQ(b.size(), 2u) << batch.all();
    EXPECT_TRUE(b[0]["within_limits"].get<bool>());
    EXPECT_FALSE(b[1]["within_limits"].get<bool>());
  }
}

// ---- 9: an IK seed outside the limits is clamped; a line's start outside them is refused.

TEST(IkSeed, SlightlyOutsideTheLimitsIsClampedInBothPlugins) {
  // The pose of the ready configuration with joint 6 at 2.9 rad, seeded from there with joint 6
  // just beyond its limit (2.95833), as a measured state can be.
  const std::string pose = "0.3950688707 0 0.2140103297 -3.1415926425 0 0.2415926536";
  const std::string seed = "0 0.3 1.3 0 1.5415927 2.97411";
  for (const char* plugin : kPlugins) {
    std::vector<std::string> args{"--plugin", plugin, "ik"};
    for (const auto& w : words(pose)) args.push_back(w);
    args.push_back("--seed");
    for (const auto& w : words(seed)) args.push_back(w);
    ProgramRun r = kinematics(args);
    EXPECT_EQ(r.code, 0) << plugin << "\n" << r.all();
    const std::vector<json> a = answers(r);
    ASSERT_EQ(a.size(), 1u);
    ASSERT_TRUE(a[0].contains("joints")) << r.out;
    EXPECT_NEAR(a[0]["joints"][5].get<double>(), 2.9, 1e-6) << plugin;

    // A line starts where the arm is: outside the limits stays refused.
    std::vector<std::string> line{"--plugin", plugin, "line", "--from"};
    for (const auto& w : words(seed)) line.push_back(w);
    line.push_back("--to");
    for (const auto& w : words("0.39 0 0.22 -3.14159 0 0.24")) line.push_back(w);
    ProgramRun l = kinematics(line);
    EXPECT_EQ(l.code, 1) << l.all();
    EXPECT_THAT(soleError(l), HasSubstr("joint 6 = 2.97411 rad is outside its limits"));
  }
}

// ---- 10: an empty topic is a cfg error with file and line.

TEST(EmptyTopic, IsACfgErrorWithFileAndLine) {
  for (const char* element : {"subscriber", "publisher"}) {
    std::string driver = readFile(STAR_SOURCE_DIR "/cfg/ArmDriver.xml");
    const std::string from =
        std::string("<") + element + " name=\"joint_state\" topic=\"joint_state\"";
    const std::string cfg = writeFile(
        scratch(std::string(element) + "_ArmDriver.xml"),
        replaced(driver, from, std::string("<") + element + " name=\"joint_state\" topic=\"\""));
    const std::string deployment = writeFile(
        scratch(std::string(element) + "_deployment.xml"),
        "<deployment name=\"empty_topic\">\n  <component name=\"ArmDriver\" library=\"arm_driver\" "
        "cfg=\"" +
            cfg +
            "\"/>\n  <component name=\"ToolInput\" library=\"tool_input\" "
            "cfg=\"ToolInput.xml\"/>\n</deployment>\n");
    ProgramRun r = deploy({deployment, "--clock", "simulated"});
    EXPECT_EQ(r.code, 2) << r.all();
    // The line of the element in the edited file.
    const size_t at = readFile(cfg).find(std::string("<") + element + " name=\"joint_state\"");
    const std::string before = readFile(cfg).substr(0, at);
    const long line = 1 + std::count(before.begin(), before.end(), '\n');
    EXPECT_THAT(r.all(), HasSubstr(cfg + ":" + std::to_string(line) + ":")) << r.all();
    EXPECT_THAT(r.all(), HasSubstr("topic is empty"));
    expectNothingMoved(r);
  }
}

// ---- 12: myp-sim-node refuses bad parameters at start, naming each (needs a master).

TEST(MypSimNodeParameters, EachBadOneIsRefusedByName) {
  if (!std::getenv("ROS_MASTER_URI")) GTEST_SKIP() << "needs a ROS master (ROS_MASTER_URI)";
  struct Case {
    std::string arg, expected;
  };
  int n = 0;
  for (const Case& c :
       {Case{"_joint_signs:=[1,2]", "~joint_signs: needs six values"},
        Case{"_joint_signs:=[1,1,1,2,1,1]", "~joint_signs: every value must be 1 or -1"},
        Case{"_die_after:=abc", "~die_after: must be an integer"},
        Case{"_rate:=0", "~rate: must be > 0"}, Case{"_rate:=fast", "~rate: must be a number"},
        Case{"_joint_state_units:=grad", "~joint_state_units: must be rad or deg"},
        Case{"_delay:=-1", "~delay: must be"}}) {
    // A node name of its own per case: private parameters stay on the master after the node
    // is gone, and the next case must not find this one's. A namespace of its own, so that a
    // running myp-sim-node is not disturbed.
    const std::string name =
        "robustness_sim_" + std::to_string(getpid()) + "_" + std::to_string(n++);
    ProgramRun r =
        runProgram({MYP_SIM_NODE_BIN, "__name:=" + name, c.arg, "_namespace:=/robustness_params"},
                   {}, "", std::chrono::seconds(30));
    EXPECT_EQ(r.code, 1) << c.arg << "\n" << r.all();
    EXPECT_THAT(r.err, HasSubstr(c.expected)) << c.arg;
    EXPECT_THAT(r.out, Not(HasSubstr("serving"))) << c.arg;
  }
}

// ---- 15: the zero seed is named as a weak start, not the goal as out of reach.

TEST(IkZeroSeed, SaysTheSeedIsWeakAndWhatToDo) {
  std::vector<std::string> args{"ik"};
  for (const auto& w : words(kGoal)) args.push_back(w);
  ProgramRun r = kinematics(args);  // the KDL plugin (the default): NR_JL from the upright arm
  EXPECT_EQ(r.code, 1) << r.all();
  const std::string error = soleError(r);
  EXPECT_THAT(error, HasSubstr("zero seed"));
  EXPECT_THAT(error, HasSubstr("--seed"));
  EXPECT_THAT(error, HasSubstr("arm_prob3_analytic_kinematics"));
  EXPECT_THAT(error, Not(HasSubstr("out of reach")));
}

// ToolEnd takes radians: a goal written in degrees ("180 0 180") is warned about, naming the goal,
// as star-kinematics fk warns of joints beyond 2 pi; one in radians is not.
TEST(ToolEndInDegrees, IsWarnedAboutNamingTheGoal) {
  ProgramRun degrees = deploy(
      {STAR_SOURCE_DIR "/cfg/deployments/prob3_sim.xml", "--clock", "simulated", "--set",
       "ToolInput.ToolEnd=0.30 0.20 0.25 3.14159265 0 3.14159265; 0.30 0.20 0.25 180 0 180"});
  EXPECT_THAT(degrees.all(),
              HasSubstr("ToolEnd goal 2: roll 180 pitch 0 yaw 180 rad: angles beyond 2 pi, "
                        "degrees given where radians are expected?"));
  EXPECT_THAT(degrees.all(), Not(HasSubstr("ToolEnd goal 1:")));
  // Just inside 2 pi: no warning.
  ProgramRun radians =
      deploy({STAR_SOURCE_DIR "/cfg/deployments/prob3_sim.xml", "--clock", "simulated", "--set",
              "ToolInput.ToolEnd=0.30 0.20 0.25 6.28 0 3.14159265"});
  EXPECT_THAT(radians.all(), Not(HasSubstr("degrees given")));
}

}  // namespace
