// The prob3_sim deployment (ArmDriver + ToolInput) as star-deploy runs it, and the soak test.
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "CollisionReference.hpp"
#include "DriverRig.hpp"
#include "KinematicsFixture.hpp"

namespace {

using namespace startest;
using ::testing::HasSubstr;

struct DeploymentRun {
  star::Status loaded = star::Status::Ok();
  star::DeploymentOutcome outcome;
  nlohmann::json result;
};

DeploymentRun runDeployment(const std::vector<std::string>& sets,
                            const std::string& file = "prob3_sim.xml") {
  DeploymentRun run;
  star::SimulatedClock clock;
  star::Runtime runtime(clock, star::PluginLoader({STAR_BUILD_LIB_DIR}));
  auto spec = star::parseDeployment(STAR_SOURCE_DIR "/cfg/deployments/" + file);
  EXPECT_TRUE(spec.ok()) << spec.message();
  std::vector<star::Override> overrides;
  for (const auto& s : sets) {
    auto o = star::parseOverride(s);
    if (!o) {
      run.loaded = o.status();
      return run;
    }
    overrides.push_back(o.value());
  }
  star::Deployment d(runtime);
  run.loaded = d.load(spec.value(), overrides);
  if (!run.loaded) return run;
  EXPECT_TRUE(d.start().ok());
  run.outcome = runtime.waitForOutcome();
  const star::Status stopped = d.stop();
  EXPECT_TRUE(stopped.ok());
  run.result = nlohmann::json::parse(d.resultLine(run.outcome, stopped));
  return run;
}

// ToolInput's summary is computed with the driver's own FK: check the joints it reports
// against the independent reference instead.
void expectJointsAtGoal(const nlohmann::json& joints, const std::string& toolEnd,
                        const std::string& label) {
  ASSERT_EQ(joints.size(), 6u) << label;
  std::istringstream in(toolEnd);
  double x, y, z, r, p, yaw;
  ASSERT_TRUE(in >> x >> y >> z >> r >> p >> yaw) << label;
  const Eigen::Isometry3d at = prob3ref::fk(arr(joints.get<std::vector<double>>()));
  EXPECT_LT((at.translation() - Eigen::Vector3d(x, y, z)).norm(), 0.001) << label;
  EXPECT_LT(rotationAngle(at.linear(), prob3ref::rpy(r, p, yaw)), 0.01) << label;
}

const char* kDefaultGoal = "0.30 0.20 0.25 3.14159265 0 3.14159265";
const std::vector<std::string> kSequence = {"0.30 0.20 0.25 3.14159265 0 3.14159265",
                                            "0.40 0.10 0.30 3.14159265 0 3.14159265",
                                            "0.35 -0.05 0.22 3.14159265 0.2 3.14159265"};
std::string toolEndOf(const std::vector<std::string>& goals) {
  std::string s = "ToolInput.ToolEnd=";
  for (size_t i = 0; i < goals.size(); ++i) s += (i ? "; " : "") + goals[i];
  return s;
}

TEST(Prob3SimDeployment, DefaultGoalIsReachedAlongTheLine) {
  DeploymentRun r = runDeployment({});
  ASSERT_TRUE(r.loaded.ok()) << r.loaded.message();
  ASSERT_EQ(r.outcome.kind, star::DeploymentOutcome::Kind::Done) << r.outcome.message;
  EXPECT_TRUE(r.outcome.success);
  EXPECT_EQ(r.result["result"], "done") << r.result.dump();
  EXPECT_TRUE(r.result["goal_reached"].get<bool>());
  EXPECT_EQ(r.result["goals_reached"], 1);
  EXPECT_EQ(r.result["motions_done"], 1);  // the driver's own fields
  EXPECT_LT(r.result["final_position_error_m"].get<double>(), 0.001);
  EXPECT_LT(r.result["final_orientation_error_rad"].get<double>(), 0.01);
  EXPECT_LT(r.result["max_path_deviation_m"].get<double>(), 0.001);
  EXPECT_GT(r.result["duration_s"].get<double>(), 0.5);
  expectJointsAtGoal(r.result["final_joints"], kDefaultGoal, "default goal");
}

TEST(Prob3SimDeployment, SequenceOfGoals) {
  DeploymentRun r = runDeployment({toolEndOf(kSequence)});
  ASSERT_TRUE(r.loaded.ok()) << r.loaded.message();
  ASSERT_EQ(r.outcome.kind, star::DeploymentOutcome::Kind::Done) << r.outcome.message;
  EXPECT_TRUE(r.outcome.success) << r.outcome.message;
  ASSERT_EQ(r.result["goals"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const auto& g = r.result["goals"][i];
    EXPECT_TRUE(g["goal_reached"].get<bool>()) << g.dump();
    expectJointsAtGoal(g["final_joints"], kSequence[i], "goal " + std::to_string(i + 1));
  }
}

// The closed-form plugin swapped in by the deployment file: the same goals, reached with the
// same joints as the KDL run (both follow the start's branch).
TEST(Prob3SimDeployment, AnalyticDeploymentReachesTheSameSequenceWithTheSameJoints) {
  const std::vector<std::string> goals(kSequence.begin(), kSequence.begin() + 2);
  DeploymentRun kdl = runDeployment({toolEndOf(goals)});
  DeploymentRun r = runDeployment({toolEndOf(goals)}, "prob3_sim_analytic.xml");
  ASSERT_TRUE(r.loaded.ok()) << r.loaded.message();
  ASSERT_EQ(r.outcome.kind, star::DeploymentOutcome::Kind::Done) << r.outcome.message;
  EXPECT_TRUE(r.outcome.success) << r.outcome.message;
  ASSERT_EQ(r.result["goals"].size(), 2u);
  ASSERT_EQ(kdl.result["goals"].size(), 2u) << kdl.outcome.message;
  for (size_t i = 0; i < 2; ++i) {
    const auto& a = r.result["goals"][i]["final_joints"];
    const auto& k = kdl.result["goals"][i]["final_joints"];
    expectJointsAtGoal(a, goals[i], "closed form, goal " + std::to_string(i + 1));
    ASSERT_EQ(a.size(), k.size());
    for (size_t j = 0; j < a.size(); ++j)
      EXPECT_NEAR(a[j].get<double>(), k[j].get<double>(), 1e-3)
          << "goal " << i + 1 << " joint " << j + 1;
  }
}

TEST(Prob3SimDeployment, UnreachableGoalInASequenceFailsTheRun) {
  DeploymentRun r =
      runDeployment({"ToolInput.ToolEnd=1.5 0 0.3 3.14159265 0 3.14159265; "
                     "0.30 0.20 0.25 3.14159265 0 3.14159265"});
  ASSERT_TRUE(r.loaded.ok());
  ASSERT_EQ(r.outcome.kind, star::DeploymentOutcome::Kind::Done);
  EXPECT_FALSE(r.outcome.success);
  EXPECT_EQ(r.result["result"], "failed");
  EXPECT_THAT(r.result["reason"].get<std::string>(), HasSubstr("1 of 2 goals reached"));
  EXPECT_FALSE(r.result["goal_reached"].get<bool>());
  EXPECT_FALSE(r.result["goals"][0]["goal_reached"].get<bool>());
  EXPECT_THAT(r.result["goals"][0]["error"].get<std::string>(), HasSubstr("no straight line"));
  EXPECT_TRUE(r.result["goals"][1]["goal_reached"].get<bool>());  // the next goal still ran
}

TEST(Prob3SimDeployment, BadToolEndStopsBeforeStartNamingTheProperty) {
  for (const char* bad : {"ToolInput.ToolEnd=0.3 0.2 nan 0 0 0", "ToolInput.ToolEnd=0.3 0.2",
                          "ToolInput.ToolEnd=x y z r p q", "ToolInput.ToolEnd=",
                          "ToolInput.ToolEnd=0.3 0.2 0.25 0 0 0;;0.3 0.2 0.25 0 0 0"}) {
    DeploymentRun r = runDeployment({bad});
    ASSERT_FALSE(r.loaded.ok()) << bad;
    EXPECT_THAT(r.loaded.message(), HasSubstr("ToolEnd")) << bad;
    EXPECT_THAT(r.loaded.message(), HasSubstr("--set")) << bad;
  }
}

long residentKiB() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return resident * sysconf(_SC_PAGESIZE) / 1024;
}

TEST(Soak, ThousandGoalsInARowAllReachedWithoutMemoryGrowth) {
  DriverRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  prob3ref::Q q = {0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0};
  // The walk stays within 0.15 m of the ready pose's tool point: wandering off, it reached the
  // edge of the workspace near the table, where hardly any random step was a feasible line.
  const Eigen::Vector3d ready = prob3ref::fk(q).translation();
  long afterWarmUp = 0;
  int reached = 0;
  Eigen::Isometry3d cameFrom = prob3ref::fk(q);
  for (int i = 0; i < 1000; ++i) {
    Eigen::Isometry3d goal = cameFrom;
    // A bounded search: from a corner where no random step is a feasible line, the walk goes
    // back the way it came (the last line, reversed).
    for (int tries = 0; tries < 20000; ++tries) {
      const Eigen::Isometry3d a = prob3ref::fk(q);
      Eigen::Vector3d d(u(rng), u(rng), u(rng));
      if (d.norm() < 1e-3) continue;
      goal = a;
      goal.translation() +=
          d.normalized() * std::uniform_real_distribution<double>(0.01, 0.08)(rng);
      goal.linear() = a.linear() * Eigen::AngleAxisd(0.1 * u(rng), Eigen::Vector3d::UnitZ());
      if ((goal.translation() - ready).norm() < 0.15 &&
          prob3ref::lineFeasibleOnBranch(q, goal, 0.1, 0.2, 0.1) &&
          collref::lineClearOfTableAndBase(q, goal))  // the driver refuses collisions
        break;
      goal = cameFrom;
    }
    cameFrom = prob3ref::fk(q);
    auto done = rig.waitFor(rig.send(star::fromEigen(goal)));
    ASSERT_TRUE(done.has_value()) << "goal " << i;
    ASSERT_EQ(done->state, ArmStatus::State::Done) << "goal " << i << ": " << done->reason;
    const Eigen::Isometry3d at = prob3ref::fk(arr(done->joints));
    if ((at.translation() - goal.translation()).norm() < 0.001 &&
        rotationAngle(at.linear(), goal.linear()) < 0.01)
      ++reached;
    q = arr(done->joints);
    rig.statuses.clear();
    rig.setpoints.clear();
    if (i == 99) afterWarmUp = residentKiB();
  }
  const long growth = residentKiB() - afterWarmUp;
  RecordProperty("rss_growth_kib_goals_100_to_1000", std::to_string(growth));
  std::cout << "[ measured ] resident memory grew by " << growth
            << " KiB from goal 100 to goal 1000\n";
  EXPECT_EQ(reached, 1000);
#ifndef __SANITIZE_ADDRESS__  // ASan's quarantine holds freed memory; it checks leaks instead
  EXPECT_LT(growth, 4096);
#endif
}

}  // namespace
