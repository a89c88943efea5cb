// star-kinematics plan as a user runs it: around a post in a scene file, to joints and to a pose,
// with samples; its failures as JSON with ok false and the reason; its usage errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>

#include "PlanningFixture.hpp"
#include "RealBinaries.hpp"

namespace {

using namespace planningtest;
using nlohmann::json;
using ::testing::HasSubstr;

const char* kLeft = "0.8 0.3 1.3 0 1.5415927 0";
const char* kRight = "-0.8 0.3 1.3 0 1.5415927 0";
const Box kPost{"post", {0.08, 0.08, 0.45}, {0.40, 0, 0.225}};

struct CliRun {
  int code = -1;
  std::string out;
  json answer;
};

// star-kinematics as a user runs it (runProgram: the environment env-star.sh sets).
CliRun plan(const std::string& args) {
  std::vector<std::string> argv{STAR_KINEMATICS_BIN};
  std::istringstream is(args);
  for (std::string w; is >> w;) argv.push_back(w);
  const startest::ProgramRun run = startest::runProgram(argv);
  return {run.code, run.out, json::parse(run.out, nullptr, false)};
}

TEST(StarKinematicsPlan, AroundAPostToJointsWithSamples) {
  const std::vector<Box> boxes{kPost};
  const std::string scene = writeScene("cli_post.xml", boxes);
  CliRun r = plan("--scene " + scene + " plan --from " + kLeft + " --to-joints " + kRight +
                  " --sample 0.01");
  ASSERT_EQ(r.code, 0) << r.out;
  const json& a = r.answer;
  EXPECT_EQ(a["ok"], true);
  EXPECT_EQ(a["planner"], "RRTConnect");
  EXPECT_GT(a["planning_time_s"].get<double>(), 0);
  EXPECT_GT(a["duration_s"].get<double>(), 0);
  EXPECT_GT(a["min_clearance_m"].get<double>(), 0);
  const auto waypoints = a["waypoints"].get<std::vector<std::vector<double>>>();
  ASSERT_GE(waypoints.size(), 3u);
  EXPECT_EQ(waypoints.front(), (std::vector<double>{0.8, 0.3, 1.3, 0, 1.5415927, 0}));
  EXPECT_EQ(waypoints.back(), (std::vector<double>{-0.8, 0.3, 1.3, 0, 1.5415927, 0}));
  ASSERT_TRUE(a.contains("limits"));
  const auto vmax = a["limits"]["max_velocity"].get<std::vector<double>>();
  ASSERT_EQ(vmax.size(), 6u);
  ASSERT_GT(a["samples"].size(), 10u);
  // Every sample clear by the reference, within the reported speed limits; the last at the goal.
  for (const json& s : a["samples"]) {
    const auto q = s["q"].get<std::vector<double>>();
    const auto qd = s["qd"].get<std::vector<double>>();
    ASSERT_EQ(referenceCollision(q, boxes), "") << "t = " << s["t"];
    for (size_t j = 0; j < 6; ++j) EXPECT_LE(std::fabs(qd[j]), vmax[j] * (1 + 1e-9));
  }
  EXPECT_EQ(a["samples"].back()["q"].get<std::vector<double>>(), waypoints.back());
  EXPECT_DOUBLE_EQ(a["samples"].back()["t"].get<double>(), a["duration_s"].get<double>());
}

// Around a post under a beam (six segments): the inner waypoints it stops at, each an index of an
// inner waypoint, and sooner than the same path stopping at every one.
TEST(StarKinematicsPlan, SaysWhereItStops) {
  const Box beam{"beam", {0.30, 0.50, 0.06}, {0.40, 0, 0.85}};
  const std::string scene = writeScene("cli_post_beam.xml", {kPost, beam});
  CliRun r = plan("--scene " + scene + " plan --from " + kLeft + " --to-joints " + kRight);
  ASSERT_EQ(r.code, 0) << r.out;
  const json& a = r.answer;
  const size_t waypoints = a["waypoints"].size();
  ASSERT_GE(waypoints, 3u);
  ASSERT_TRUE(a["stops"].is_array()) << r.out;
  const auto stops = a["stops"].get<std::vector<size_t>>();
  EXPECT_LT(stops.size(), waypoints - 2) << "it passes some waypoint without a stop";
  for (size_t i : stops) {
    EXPECT_GE(i, 1u);
    EXPECT_LE(i, waypoints - 2);
  }
  EXPECT_LE(a["colliding_blends"].get<size_t>(), stops.size());
  EXPECT_LT(a["duration_s"].get<double>(), a["stopping_duration_s"].get<double>());
}

TEST(StarKinematicsPlan, ToAPoseBehindThePost) {
  const std::string scene = writeScene("cli_post_pose.xml", {kPost});
  // The tool at kRight; the closed-form plugin (KDL's NR_JL does not converge from kLeft, 1.6 rad
  // away in joint 1).
  CliRun r = plan("--plugin arm_prob3_analytic_kinematics --scene " + scene + " plan --from " +
                  kLeft + " --to 0.2752471329 -0.2834050608 0.2140103297 3.14159265 0 2.34159265");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.answer["planner"], "RRTConnect");
}

TEST(StarKinematicsPlan, FailuresAreJsonWithTheReason) {
  const std::string scene = writeScene(
      "cli_crate.xml", {{"crate", {0.1, 0.1, 0.1}, {0.2752471329, -0.2834050608, 0.27}}});
  CliRun r = plan("--scene " + scene + " plan --from " + kLeft + " --to-joints " + kRight);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(r.answer["ok"], false);
  EXPECT_EQ(r.answer["code"], "goal in collision");
  EXPECT_THAT(r.answer["error"].get<std::string>(), HasSubstr("scene:crate"));
  // A goal pose inside an obstacle is said before any IK.
  CliRun under = plan("plan --from " + std::string(kLeft) + " --to 0.3 0.2 -0.05 3.14159265 0 0");
  EXPECT_EQ(under.code, 1) << under.out;
  EXPECT_THAT(under.answer["error"].get<std::string>(), HasSubstr("under the table"));
}

TEST(StarKinematicsPlan, UsageErrors) {
  for (const std::string& args :
       {std::string("plan --from ") + kLeft,
        std::string("plan --from ") + kLeft + " --to-joints " + kRight + " --to 0.3 0 0.3 0 0 0",
        std::string("plan --from ") + kLeft + " --to-joints 0 0 0",
        std::string("plan --from 0 0 nan 0 0 0 --to-joints ") + kRight,
        std::string("--no-collision plan --from ") + kLeft + " --to-joints " + kRight}) {
    CliRun r = plan(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_EQ(r.answer["ok"], false) << args;
  }
}

}  // namespace
