// Files that STAR opens by name, through the real programs (issue 24, point 11): a FIFO in place
// of a file is refused at once, not waited on (open() of a FIFO blocked forever, deaf to SIGINT
// and SIGTERM); a URDF joint graph deeper than the named limit (1000 joints) is refused before
// kdl_parser, which overflowed the stack 10,000 links deep, and the loop check is linear (100,000
// links hung in it).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <sstream>

#include "ChildProcess.hpp"
#include "Programs.hpp"

namespace {

using startest::deploy;
using startest::expectNothingMoved;
using startest::kinematics;
using startest::kPlugins;
using startest::pluginCfg;
using startest::ProgramRun;
using startest::runProgram;
using startest::scratch;
using startest::soleError;
using startest::writeFile;
using ::testing::HasSubstr;

const std::string kSim = STAR_SOURCE_DIR "/cfg/deployments/prob3_sim.xml";
// A run that waited on a FIFO would be killed at this bound (code -1).
constexpr std::chrono::seconds kBound(30);

std::string fifo(const std::string& name) {
  const std::string path = scratch(name);
  unlink(path.c_str());
  EXPECT_EQ(mkfifo(path.c_str(), 0600), 0) << path;
  return path;
}

ProgramRun bounded(std::vector<std::string> argv) { return runProgram(argv, {}, "", kBound); }

TEST(FifoInPlaceOfAFile, TheDeploymentFileIsRefusedAtOnce) {
  const std::string f = fifo("deployment.xml");
  ProgramRun r = bounded({STAR_DEPLOY_BIN, f, "--clock", "simulated"});
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_THAT(r.all(), HasSubstr(f + ": not a regular file (a FIFO), so not a deployment file"));
  expectNothingMoved(r);
}

TEST(FifoInPlaceOfAFile, StarKinematicsCfgIsRefusedAtOnce) {
  const std::string f = fifo("kinematics.xml");
  ProgramRun r = bounded({STAR_KINEMATICS_BIN, "--cfg", f, "fk", "0", "0", "0", "0", "0", "0"});
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_THAT(soleError(r), HasSubstr(f + ": not a regular file (a FIFO)"));
}

TEST(FifoInPlaceOfAFile, UrdfAndSceneAndComponentCfgAreRefusedAtOnce) {
  const std::string f = fifo("file");
  for (const std::string& set : {"ArmDriver.Kinematics.Urdf=" + f, "ArmDriver.Collision.Urdf=" + f,
                                 "ArmDriver.Collision.Scene=" + f}) {
    ProgramRun r = bounded({STAR_DEPLOY_BIN, kSim, "--clock", "simulated", "--set", set});
    EXPECT_EQ(r.code, 2) << set << "\n" << r.all();
    EXPECT_THAT(r.all(), HasSubstr(f + "' is not a file (a FIFO, not a regular file)")) << set;
    expectNothingMoved(r);
  }
  const std::string deployment =
      writeFile(scratch("deployment.xml"),
                "<deployment name=\"fifo_cfg\">\n  <component name=\"ToolInput\" "
                "library=\"tool_input\" cfg=\"" +
                    f + "\"/>\n</deployment>\n");
  ProgramRun r = bounded({STAR_DEPLOY_BIN, deployment, "--clock", "simulated"});
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_THAT(r.all(), HasSubstr("not a regular file")) << r.all();
}

// The scene file swapped for a FIFO while the deployment runs: the SIGHUP reload is refused
// without waiting on it, and the run goes on to its goal.
TEST(FifoInPlaceOfAFile, SighupWithTheSceneSwappedForAFifoDoesNotBlock) {
  unlink(scratch("scene.xml").c_str());  // a FIFO of an earlier run: writing it would block
  const std::string scene = writeFile(scratch("scene.xml"),
                                      "<scene>\n  <halfspace name=\"table\" normal=\"0 0 1\" "
                                      "offset=\"0\"/>\n</scene>\n");
  std::string command = "exec env";
  for (const auto& [k, v] : startest::starEnvironment()) command += " " + k + "=" + *v;
  // A short, slow line (60 mm at 20 mm/s): the reload lands mid-motion.
  command +=
      std::string(" ") + STAR_DEPLOY_BIN + " " + kSim +
      " --set 'ToolInput.ToolEnd=0.3951 0.06 0.2140 3.14159265 0 3.14159265'" +
      " --set ArmDriver.Kinematics.MaxToolSpeed=0.02 --set ArmDriver.Collision.Scene=" + scene;
  startest::ChildProcess run({"/bin/sh", "-c", command}, scratch("run.log"));
  ASSERT_TRUE(run.waitForOutput("waypoint", std::chrono::seconds(60))) << run.output();
  unlink(scene.c_str());
  ASSERT_EQ(mkfifo(scene.c_str(), 0600), 0);
  ASSERT_EQ(kill(run.pid(), SIGHUP), 0);
  EXPECT_TRUE(run.waitForOutput("reload refused", std::chrono::seconds(20))) << run.output();
  const int code = run.wait(std::chrono::seconds(60));
  const std::string out = run.output();
  EXPECT_EQ(code, 0) << out;
  EXPECT_THAT(out, HasSubstr(scene + "' is not a file (a FIFO, not a regular file)"));
  EXPECT_THAT(out, HasSubstr("\"goal_reached\":true"));
}

// prob3.urdf with a branch of `depth` links hanging from base_link by fixed joints: the arm's
// chain is untouched, the tree is `depth` joints deep.
std::string deepUrdf(size_t depth) {
  std::ostringstream branch;
  for (size_t i = 1; i <= depth; ++i)
    branch << "  <link name=\"deep" << i << "\"/>\n  <joint name=\"deep_joint" << i
           << "\" type=\"fixed\">\n    <parent link=\""
           << (i == 1 ? std::string("base_link") : "deep" + std::to_string(i - 1))
           << "\"/>\n    <child link=\"deep" << i << "\"/>\n  </joint>\n";
  return writeFile(
      scratch("deep" + std::to_string(depth) + ".urdf"),
      startest::replaced(startest::prob3Urdf(), "</robot>", branch.str() + "</robot>"));
}

TEST(DeepUrdf, AThousandJointsDeepIsReadAndOneMoreIsRefusedByItsLimit) {
  for (const char* plugin : kPlugins) {
    const std::string inside = pluginCfg(plugin, {{"Urdf", deepUrdf(1000)}});
    ProgramRun ok =
        bounded({STAR_KINEMATICS_BIN, "--cfg", inside, "fk", "0", "0", "0", "0", "0", "0"});
    EXPECT_EQ(ok.code, 0) << plugin << "\n" << ok.all();
    const std::string outside = pluginCfg(plugin, {{"Urdf", deepUrdf(1001)}});
    ProgramRun no =
        bounded({STAR_KINEMATICS_BIN, "--cfg", outside, "fk", "0", "0", "0", "0", "0", "0"});
    EXPECT_EQ(no.code, 2) << plugin << "\n" << no.all();
    EXPECT_THAT(soleError(no),
                HasSubstr("link 'deep1001' is 1001 joints below the root link: more than 1000 "
                          "(the URDF depth limit"));
  }
}

TEST(DeepUrdf, TenAndAHundredThousandLinksAreRefusedQuicklyByEveryProgram) {
  for (size_t depth : {10000, 100000}) {
    const std::string urdf = deepUrdf(depth);
    const auto start = std::chrono::steady_clock::now();
    const std::string cfg = pluginCfg("arm_prob3_kinematics", {{"Urdf", urdf}});
    ProgramRun k = bounded({STAR_KINEMATICS_BIN, "--cfg", cfg, "fk", "0", "0", "0", "0", "0", "0"});
    EXPECT_EQ(k.code, 2) << depth << "\n" << k.all();
    EXPECT_THAT(soleError(k), HasSubstr("more than 1000 (the URDF depth limit"));
    ProgramRun d =
        bounded({STAR_DEPLOY_BIN, kSim, "--clock", "simulated", "--set",
                 "ArmDriver.Kinematics.Urdf=" + urdf, "--set", "ArmDriver.Collision.Urdf=" + urdf});
    EXPECT_EQ(d.code, 2) << depth << "\n" << d.all();
    EXPECT_THAT(d.all(), HasSubstr("more than 1000 (the URDF depth limit"));
    expectNothingMoved(d);
    // Linear: seconds, where the quadratic walk took hours.
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20)) << depth;
  }
}

// A DOCTYPE (where entities are declared) is refused by name and line, in both plugins; the same
// words in a comment are only a comment.
TEST(UrdfDoctype, IsRefusedByNameAndACommentedOneIsNot) {
  const std::string urdf = startest::prob3Urdf();
  const std::string withDoctype = writeFile(
      scratch("doctype.urdf"),
      startest::replaced(urdf, "<robot", "<!DOCTYPE robot [ <!ENTITY len \"0.1\"> ]>\n<robot"));
  const std::string commented =
      writeFile(scratch("commented.urdf"),
                startest::replaced(urdf, "<robot", "<!-- <!DOCTYPE robot> &len; -->\n<robot"));
  const std::string text = startest::readFile(withDoctype);
  const std::string line = std::to_string(
      1 + std::count(text.begin(), text.begin() + static_cast<long>(text.find("<!DOCTYPE")), '\n'));
  for (const char* plugin : kPlugins) {
    ProgramRun no =
        bounded({STAR_KINEMATICS_BIN, "--cfg", pluginCfg(plugin, {{"Urdf", withDoctype}}), "fk",
                 "0", "0", "0", "0", "0", "0"});
    EXPECT_EQ(no.code, 2) << no.all();
    EXPECT_THAT(soleError(no), HasSubstr("URDF " + withDoctype + ":" + line +
                                         ": DOCTYPE is not accepted in a URDF: no DOCTYPE, no "
                                         "entities"));
    ProgramRun ok = bounded({STAR_KINEMATICS_BIN, "--cfg", pluginCfg(plugin, {{"Urdf", commented}}),
                             "fk", "0", "0", "0", "0", "0", "0"});
    EXPECT_EQ(ok.code, 0) << ok.all();
  }
}

}  // namespace
