// star-kinematics and the plugin cfg it is given (issue 16, item 7): the file's plugin= attribute
// names the plugin, a --plugin naming another is refused, a missing shipped cfg is said, and the
// plugins' log lines show on stderr from --log-level on.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "RealBinaries.hpp"

namespace {

using startest::ProgramRun;
using startest::runProgram;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kAnalyticCfg = STAR_SOURCE_DIR "/cfg/plugins/arm_prob3_analytic_kinematics.xml";
const std::string kKdlCfg = STAR_SOURCE_DIR "/cfg/plugins/arm_prob3_kinematics.xml";

ProgramRun kinematics(std::vector<std::string> args,
                      std::map<std::string, std::optional<std::string>> env = {}) {
  args.insert(args.begin(), STAR_KINEMATICS_BIN);
  return runProgram(args, std::move(env));
}

std::string error(const ProgramRun& r) {
  return nlohmann::json::parse(r.out).value("error", std::string("(no error in: ") + r.out + ")");
}

const std::vector<std::string> kFk{"fk", "0", "0.3", "1.3", "0", "1.5415927", "0"};

std::vector<std::string> with(std::vector<std::string> options) {
  options.insert(options.end(), kFk.begin(), kFk.end());
  return options;
}

TEST(StarKinematicsCfg, TheFilesPluginRunsWhenNoPluginIsNamed) {
  ProgramRun r = kinematics(with({"--cfg", kAnalyticCfg}));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_THAT(r.err, HasSubstr("[info] [arm_prob3_analytic_kinematics] closed form from"));
  EXPECT_THAT(r.err, Not(HasSubstr("[arm_prob3_kinematics]")));
}

TEST(StarKinematicsCfg, AFileOfAnotherPluginIsRefusedEitherWay) {
  ProgramRun r = kinematics(with({"--plugin", "arm_prob3_kinematics", "--cfg", kAnalyticCfg}));
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_THAT(error(r), HasSubstr("--cfg " + kAnalyticCfg +
                                  " holds the properties of plugin "
                                  "'arm_prob3_analytic_kinematics', not of "
                                  "'arm_prob3_kinematics': leave --plugin out"));
  ProgramRun back =
      kinematics(with({"--plugin", "arm_prob3_analytic_kinematics", "--cfg", kKdlCfg}));
  EXPECT_EQ(back.code, 2) << back.all();
  EXPECT_THAT(error(back), HasSubstr("holds the properties of plugin 'arm_prob3_kinematics', not "
                                     "of 'arm_prob3_analytic_kinematics'"));
  EXPECT_THAT(back.err, Not(HasSubstr("closed form from")));  // nothing was loaded
}

TEST(StarKinematicsCfg, AMissingShippedCfgIsSaidAndTheDefaultsRun) {
  // The URDF is found, the shipped plugin cfg files are not.
  ProgramRun r = kinematics(kFk, {{"STAR_CFG_PATH", std::string(STAR_SOURCE_DIR "/urdf")}});
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_THAT(r.err, HasSubstr("star-kinematics: warning: plugin arm_prob3_kinematics runs with "
                               "its built-in defaults: file 'plugins/arm_prob3_kinematics.xml' "
                               "not found (searched "));
  // Every folder it looked in, the working directory's first.
  EXPECT_THAT(r.err, HasSubstr(STAR_SOURCE_DIR "/urdf/plugins/arm_prob3_kinematics.xml"));
  EXPECT_THAT(r.err, HasSubstr("(give --cfg FILE)"));
  ProgramRun shipped = kinematics(kFk);
  EXPECT_THAT(shipped.err, Not(HasSubstr("warning")));
}

TEST(StarKinematicsCfg, InfoLinesShowUnlessTheLogLevelIsHigher) {
  ProgramRun r = kinematics(kFk);
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_THAT(r.err, HasSubstr("[info] [arm_prob3_kinematics] KDL chain base_link -> tcp_link"));
  ProgramRun quiet = kinematics(with({"--log-level", "warn"}));
  ASSERT_EQ(quiet.code, 0) << quiet.all();
  EXPECT_THAT(quiet.err, Not(HasSubstr("[info]")));
  ProgramRun bad = kinematics(with({"--log-level", "loud"}));
  EXPECT_EQ(bad.code, 2) << bad.all();
  EXPECT_THAT(error(bad), HasSubstr("--log-level"));
}

}  // namespace
