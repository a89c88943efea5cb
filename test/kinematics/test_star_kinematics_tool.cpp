// star-kinematics as a user runs it, with both plugins: every subcommand, batch mode, CSV,
// failures and usage errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

namespace {

using ::testing::HasSubstr;

struct ToolRun {
  int code = -1;
  std::string out;
};

ToolRun tool(const std::string& args, const std::string& input = "") {
  // One input file per process: ctest runs these tests in parallel.
  const std::string in =
      ::testing::TempDir() + "/star_kinematics_in_" + std::to_string(getpid()) + ".txt";
  std::ofstream(in) << input;
  const std::string cmd = std::string("STAR_PLUGIN_PATH=") + STAR_BUILD_LIB_DIR +
                          " STAR_CFG_PATH=" STAR_SOURCE_DIR "/cfg:" STAR_SOURCE_DIR "/urdf " +
                          STAR_BIN_DIR "/star-kinematics " + args + " < " + in + " 2>/dev/null";
  ToolRun r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class StarKinematicsTool : public ::testing::TestWithParam<std::string> {
 protected:
  std::string plugin() const { return "--plugin " + GetParam() + " "; }
};

TEST_P(StarKinematicsTool, FkIkAndLine) {
  ToolRun fk = tool(plugin() + "fk 0 0 0 0 0 0");
  ASSERT_EQ(fk.code, 0) << fk.out;
  auto j = nlohmann::json::parse(fk.out);
  EXPECT_NEAR(j["position"][2].get<double>(), 1.3785, 1e-12);
  EXPECT_EQ(j["rotation"].size(), 3u);
  EXPECT_EQ(j["rpy"].size(), 3u);

  ToolRun ik =
      tool(plugin() + "ik 0.3 0.2 0.25 3.14159265 0 3.14159265 --seed 0 0.3 1.3 0 1.5415927 0");
  ASSERT_EQ(ik.code, 0) << ik.out;
  const auto q = nlohmann::json::parse(ik.out)["joints"].get<std::vector<double>>();
  ASSERT_EQ(q.size(), 6u);
  std::string qs;
  for (double v : q) qs += std::to_string(v) + " ";
  ToolRun back = tool(plugin() + "fk " + qs);
  auto p = nlohmann::json::parse(back.out)["position"];
  EXPECT_NEAR(p[0].get<double>(), 0.3, 1e-5);
  EXPECT_NEAR(p[1].get<double>(), 0.2, 1e-5);

  const std::string csv = ::testing::TempDir() + "/line_" + GetParam() + ".csv";
  ToolRun line = tool(plugin() +
                      "line --from 0 0.3 1.3 0 1.5415927 0 --to 0.245 0.26 0.214 "
                      "3.14159265 0 3.14159265 --csv " +
                      csv);
  ASSERT_EQ(line.code, 0) << line.out;
  auto l = nlohmann::json::parse(line.out);
  EXPECT_TRUE(l["ok"].get<bool>());
  EXPECT_EQ(l["points"].size(), 344u);  // 302 waypoints, 42 more where the profile is slow
  EXPECT_LT(l["max_path_deviation_m"].get<double>(), 0.001);
  EXPECT_GT(l["duration_s"].get<double>(), 0.5);
  std::ifstream f(csv);
  std::string header;
  std::getline(f, header);
  EXPECT_EQ(header, "t,q1,q2,q3,q4,q5,q6,v1,v2,v3,v4,v5,v6,x,y,z,deviation_m");
  int rows = 0;
  for (std::string row; std::getline(f, row);) ++rows;
  EXPECT_EQ(rows, 344);
}

// Every sample's velocity and acceleration, and the jerk between two samples, within the
// limits the answer reports (LimitMargin applied); the last sample at rest, at the duration.
void expectSamplesWithinTheirLimits(const nlohmann::json& a) {
  const auto& samples = a["samples"];
  ASSERT_GT(samples.size(), 50u);
  EXPECT_EQ(samples.back()["t"].get<double>(), a["duration_s"].get<double>());
  EXPECT_EQ(samples.back()["qd"].get<std::vector<double>>(), std::vector<double>(6, 0.0));
  const auto vmax = a["limits"]["max_velocity"].get<std::vector<double>>();
  const auto amax = a["limits"]["max_acceleration"].get<std::vector<double>>();
  const auto jmax = a["limits"]["max_jerk"].get<std::vector<double>>();
  ASSERT_EQ(vmax.size(), 6u);
  ASSERT_EQ(amax.size(), 6u);
  ASSERT_EQ(jmax.size(), 6u);
  for (size_t i = 0; i < samples.size(); ++i)
    for (size_t j = 0; j < 6; ++j) {
      const auto& s = samples[i];
      EXPECT_LE(std::fabs(s["qd"][j].get<double>()), vmax[j] * (1 + 1e-9)) << s.dump();
      EXPECT_LE(std::fabs(s["qdd"][j].get<double>()), amax[j] * (1 + 1e-6)) << s.dump();
      // The first against rest before the motion.
      const double before = i == 0 ? 0.0 : samples[i - 1]["qdd"][j].get<double>();
      const double dt = s["t"].get<double>() - (i == 0 ? 0.0 : samples[i - 1]["t"].get<double>());
      if (dt <= 0) continue;
      const double jerk = std::fabs(s["qdd"][j].get<double>() - before) / dt;
      EXPECT_LE(jerk, jmax[j] * (1 + 1e-6)) << "sample " << i << " joint " << j + 1;
    }
}

// A JOINT motion with samples every 10 ms: it ends at rest on the goal at the last sample, exactly
// at its duration; every sample's velocity, acceleration and jerk (between samples) is within the
// limits it reports (LimitMargin applied); at half the speed it takes twice as long within half
// the velocity limits.
TEST_P(StarKinematicsTool, JointMotionWithSamples) {
  const std::string from = "--from 0 0.3 1.3 0 1.5415927 0 ", to = "--to 0.5 0.2 1.0 0.3 1.2 0.4 ";
  ToolRun full = tool(plugin() + "joint " + from + to + "--sample 0.01");
  ASSERT_EQ(full.code, 0) << full.out;
  auto a = nlohmann::json::parse(full.out);
  const double duration = a["duration_s"].get<double>();
  EXPECT_EQ(a["samples"].back()["q"].get<std::vector<double>>(),
            (std::vector<double>{0.5, 0.2, 1.0, 0.3, 1.2, 0.4}));
  const auto vmax = a["limits"]["max_velocity"].get<std::vector<double>>();
  expectSamplesWithinTheirLimits(a);
  ToolRun half = tool(plugin() + "joint " + from + to + "--speed-scale 0.5");
  ASSERT_EQ(half.code, 0) << half.out;
  auto h = nlohmann::json::parse(half.out);
  EXPECT_NEAR(h["duration_s"].get<double>(), 2 * duration, 1e-9);
  EXPECT_NEAR(h["limits"]["max_velocity"][0].get<double>(), 0.5 * vmax[0], 1e-12);
  EXPECT_FALSE(h.contains("samples"));
  // A goal outside the limits is a usage error naming it.
  ToolRun outside = tool(plugin() + "joint " + from + "--to 0 3 0 0 0 0");
  EXPECT_EQ(outside.code, 2) << outside.out;
  EXPECT_NE(outside.out.find("--to"), std::string::npos) << outside.out;
}

// The same for LINEAR motions, on lines in several directions: velocity, acceleration and jerk
// of every joint within the limits at every sample, ending at rest on the goal.
TEST_P(StarKinematicsTool, LineMotionsWithSamplesKeepEveryJointWithinItsLimits) {
  for (const char* to :
       {"0.245 0.26 0.214 3.14159265 0 3.14159265", "0.405 0.257 0.45 3.142 0.393 3.313",
        "0.323 -0.21 0.253 3.142 0.215 3.514", "0.223 0.06 0.161 3.142 -0.242 3.05"}) {
    SCOPED_TRACE(to);
    ToolRun line =
        tool(plugin() + "line --from 0 0.3 1.3 0 1.5415927 0 --to " + to + " --sample 0.01");
    ASSERT_EQ(line.code, 0) << line.out;
    auto a = nlohmann::json::parse(line.out);
    ASSERT_TRUE(a["ok"].get<bool>()) << line.out;
    expectSamplesWithinTheirLimits(a);
    EXPECT_EQ(a["samples"].back()["q"], a["points"].back()["q"]);
  }
}

TEST_P(StarKinematicsTool, BatchModeAnswersOneLinePerRequest) {
  ToolRun fk = tool(plugin() + "fk -", "0 0 0 0 0 0\n0.1 0.2 0.3 0.4 0.5 0.6\nnot numbers\n");
  EXPECT_EQ(fk.code, 1);  // one request failed
  std::istringstream lines(fk.out);
  std::string a, b, c;
  std::getline(lines, a);
  std::getline(lines, b);
  std::getline(lines, c);
  EXPECT_NEAR(nlohmann::json::parse(a)["position"][2].get<double>(), 1.3785, 1e-12);
  EXPECT_TRUE(nlohmann::json::parse(b).contains("position"));
  EXPECT_FALSE(nlohmann::json::parse(c)["ok"].get<bool>());
  ToolRun ik = tool(plugin() + "ik -",
                    "0.3 0.2 0.25 3.14159265 0 3.14159265 0 0.3 1.3 0 1.5415927 0\n"
                    "0 0 1.3785 0 0 0\n");  // the zero pose, from the zero seed
  EXPECT_EQ(ik.code, 0) << ik.out;
  std::istringstream ls(ik.out);
  std::getline(ls, a);
  std::getline(ls, b);
  EXPECT_EQ(nlohmann::json::parse(a)["joints"].size(), 6u);
  EXPECT_EQ(nlohmann::json::parse(b)["joints"].size(), 6u);
}

TEST_P(StarKinematicsTool, FailuresAndUsageErrors) {
  ToolRun far =
      tool(plugin() + "line --from 0 0.3 1.3 0 1.5415927 0 --to 1.2 0 0.3 3.14159265 0 3.14159265");
  EXPECT_EQ(far.code, 1);
  auto j = nlohmann::json::parse(far.out);
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_THAT(j["error"].get<std::string>(), HasSubstr("waypoint"));
  EXPECT_GT(j["completed_fraction"].get<double>(), 0.0);
  EXPECT_EQ(tool(plugin() + "ik 3 0 0 0 0 0").code, 1);
  EXPECT_EQ(tool(plugin() + "fk 0 0 0").code, 2);
  EXPECT_EQ(tool(plugin() + "fk 0 0 nan 0 0 0").code, 2);
  EXPECT_EQ(tool(plugin() + "frobnicate").code, 2);
  EXPECT_EQ(tool("--plugin no_such_plugin fk 0 0 0 0 0 0").code, 2);
}

INSTANTIATE_TEST_SUITE_P(BothPlugins, StarKinematicsTool,
                         ::testing::Values("arm_prob3_kinematics",
                                           "arm_prob3_analytic_kinematics"));

}  // namespace
