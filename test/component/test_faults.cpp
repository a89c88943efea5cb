// Faults and the runtime's answers to them (issue 11): the one result line in every way a run
// ends (done, a component's error, SIGINT/SIGTERM, a timeout, deployments without ToolInput),
// ToolInput's timeouts, and late driver cycles. In process on the simulated clock where time
// matters, and through star-deploy as a user runs it for exit codes and stdout.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "ChildProcess.hpp"
#include "DriverRig.hpp"
#include "KinematicsFixture.hpp"

namespace {

using namespace startest;
using namespace std::chrono_literals;
using ::testing::HasSubstr;
using Kind = star::DeploymentOutcome::Kind;

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// --- in process ---------------------------------------------------------------------------

struct InProcessRun {
  star::DeploymentOutcome outcome;
  nlohmann::json result;
  double endedAt_s = 0;  // simulated time of the outcome
};

// A deployment on the simulated clock. `during`, if given, runs in a thread that holds time
// (a Participant) before the test waits for the outcome: it may sleep to a simulated time and
// act there (stop a component, request a stop), deterministically.
using During = std::function<void(star::SimulatedClock::Participant&, star::SimulatedClock&,
                                  star::Runtime&, star::Deployment&)>;
InProcessRun runInProcess(const std::string& deploymentFile, const std::vector<std::string>& sets,
                          const During& during = {},
                          const std::function<void(star::Runtime&)>& beforeStart = {}) {
  InProcessRun run;
  star::SimulatedClock clock;
  star::Runtime runtime(clock, star::PluginLoader({STAR_BUILD_LIB_DIR}));
  auto spec = star::parseDeployment(deploymentFile);
  EXPECT_TRUE(spec.ok()) << spec.message();
  if (!spec) return run;
  std::vector<star::Override> overrides;
  for (const auto& s : sets) overrides.push_back(star::parseOverride(s).value());
  star::Deployment d(runtime);
  const star::Status loaded = d.load(spec.value(), overrides);
  EXPECT_TRUE(loaded.ok()) << loaded.message();
  if (!loaded) return run;
  if (beforeStart) beforeStart(runtime);
  {
    // Holds time from before the start, so that `during` sees it from t = 0.
    star::SimulatedClock::Participant holder(clock);
    EXPECT_TRUE(d.start().ok());
    if (during) during(holder, clock, runtime, d);
  }
  run.outcome = runtime.waitForOutcome();
  run.endedAt_s = star::toSeconds(clock.now());
  const star::Status stopped = d.stop();
  EXPECT_TRUE(stopped.ok()) << stopped.message();
  run.result = nlohmann::json::parse(d.resultLine(run.outcome, stopped));
  return run;
}

const std::string kProb3Sim = STAR_SOURCE_DIR "/cfg/deployments/prob3_sim.xml";

// The race of issue 11: the driver's Error and ToolInput's report both end the run; whichever
// comes first, the result line is there, says why, and has ToolInput's fields.
TEST(ResultLine, RefusedSetpointsGiveTheResultEveryTime) {
  for (int i = 0; i < 20; ++i) {
    std::vector<std::string> sets = {"ArmDriver.ArmInterface.RefuseSetpointsAfter=40"};
    if (i % 2) sets.push_back("ArmDriver.ArmInterface.TrackingGain=0.1");
    const InProcessRun r = runInProcess(kProb3Sim, sets);
    const std::string label = "run " + std::to_string(i) + ": " + r.result.dump();
    EXPECT_FALSE(r.outcome.success) << label;
    EXPECT_EQ(r.result["result"], "failed") << label;
    EXPECT_THAT(r.result["reason"].get<std::string>(), HasSubstr("refused the setpoint")) << label;
    EXPECT_EQ(r.result["goal_reached"], false) << label;
    EXPECT_EQ(r.result["goals_reached"], 0) << label;
    EXPECT_EQ(r.result["goals_total"], 1) << label;
    EXPECT_EQ(r.result["final_joints"].size(), 6u) << label;
    EXPECT_EQ(r.result["motions_failed"], 1) << label;  // the driver's fields too
    if (HasFailure()) return;
  }
}

// Interrupted in the middle of the second goal: the first is reported reached, the second
// unfinished.
TEST(ResultLine, InterruptedRunReportsTheGoalsSoFar) {
  const InProcessRun r = runInProcess(
      kProb3Sim,
      {"ToolInput.ToolEnd=0.30 0.20 0.25 3.14159265 0 3.14159265; "
       "0.40 0.10 0.30 3.14159265 0 3.14159265"},
      [](star::SimulatedClock::Participant& me, star::SimulatedClock&, star::Runtime& runtime,
         star::Deployment&) {
        me.sleepUntil(star::fromSeconds(2.5));  // goal 1 takes 1.5 s, goal 2 more than 1 s
        runtime.requestStop("SIGINT");
      });
  ASSERT_EQ(r.outcome.kind, Kind::StopRequested);
  EXPECT_EQ(r.result["result"], "interrupted") << r.result.dump();
  EXPECT_EQ(r.result["reason"], "stopped by SIGINT");
  EXPECT_EQ(r.result["goal_reached"], false);
  EXPECT_EQ(r.result["goals_reached"], 1);
  ASSERT_EQ(r.result["goals"].size(), 2u) << r.result.dump();
  EXPECT_EQ(r.result["goals"][0]["goal_reached"], true);
  EXPECT_EQ(r.result["goals"][1]["goal_reached"], false);
  EXPECT_THAT(r.result["goals"][1]["error"].get<std::string>(), HasSubstr("unfinished"));
  EXPECT_EQ(r.result["final_joints"].size(), 6u);
}

// A driver that takes the goals (something subscribes to tool_command) but never says a word:
// ToolInput gives up after DriverTimeout, on the simulated clock exactly then.
TEST(ToolInputTimeouts, ADriverThatNeverAnswersEndsTheRunWithATimeout) {
  star::VSubscriber<star::manipulation_msgs::ToolMotionCommand> silent{"silent",
                                                                       star::Semantics::queue(8)};
  const std::string deployment = writeTemp(
      "tool_input_only_deployment.xml",
      "<deployment name=\"input_only\"><component name=\"ToolInput\" library=\"tool_input\" "
      "cfg=\"ToolInput.xml\"/></deployment>\n");
  const InProcessRun r =
      runInProcess(deployment, {"ToolInput.DriverTimeout=3"}, {}, [&](star::Runtime& runtime) {
        silent.bind("tool_command", "inprocess");
        silent.setPath("test.silent");
        ASSERT_TRUE(runtime.inProcess().connect(silent).ok());
        silent.setActive(true);
      });
  ASSERT_EQ(r.outcome.kind, Kind::Timeout) << r.outcome.message;
  EXPECT_NEAR(r.endedAt_s, 3.0, 1e-6);
  EXPECT_EQ(r.result["result"], "timeout") << r.result.dump();
  const std::string reason = r.result["reason"];
  EXPECT_THAT(reason, HasSubstr("no status from the driver on topic 'arm_status'"));
  EXPECT_THAT(reason, HasSubstr("DriverTimeout"));
  EXPECT_THAT(reason, HasSubstr("1 subscriber(s) on topic 'tool_command'"));
  EXPECT_EQ(r.result["goals_reached"], 0);
  EXPECT_EQ(silent.received(), 0u);  // no goal was sent to a driver that never said it is ready
}

// The driver goes away mid-motion (its component stopped, as a killed driver would): ToolInput
// waits for the rest of the planned motion plus GoalTimeoutMargin after the last progress
// status, then ends the run with a timeout.
TEST(ToolInputTimeouts, ADriverThatStopsReportingMidMotionEndsTheRunWithATimeout) {
  double stoppedAt = 0;
  const InProcessRun r =
      runInProcess(kProb3Sim, {"ToolInput.SpeedScale=0.2", "ToolInput.GoalTimeoutMargin=2"},
                   [&](star::SimulatedClock::Participant& me, star::SimulatedClock& clock,
                       star::Runtime&, star::Deployment& d) {
                     me.sleepUntil(star::fromSeconds(1.0));
                     ASSERT_TRUE(d.find("ArmDriver")->stop().ok());
                     stoppedAt = star::toSeconds(clock.now());
                   });
  ASSERT_EQ(r.outcome.kind, Kind::Timeout) << r.outcome.message;
  EXPECT_EQ(r.result["result"], "timeout") << r.result.dump();
  EXPECT_THAT(r.result["reason"].get<std::string>(),
              HasSubstr("goal 1: no progress or end reported by the driver"));
  EXPECT_THAT(r.result["reason"].get<std::string>(), HasSubstr("GoalTimeoutMargin"));
  // The line at 0.2 of the speed takes several seconds: the wait is the rest of it plus 2 s.
  EXPECT_GT(r.endedAt_s, stoppedAt + 2.0);
  EXPECT_LT(r.endedAt_s, 20.0);
  EXPECT_EQ(r.result["goal_reached"], false);
  EXPECT_THAT(r.result["error"].get<std::string>(), HasSubstr("no progress or end reported"));
}

// --- late cycles --------------------------------------------------------------------------

// A participant that spends simulated time while the driver waits for its next period makes
// that period late by up to three periods. The trajectory's time must not jump: every step
// between two setpoints stays within the speed limit of one period, the goal is reached, and
// the late cycles are counted.
TEST(LateCycles, NeverMakeTheSetpointsJump) {
  DriverRig rig;
  ASSERT_TRUE(rig.configure().ok());
  ASSERT_TRUE(rig.start().ok());
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> pause(1, 15), late(0, 30);
  const star::Transform3D goal = star::Transform3D::fromXYZRPY(0.30, 0.20, 0.25, M_PI, 0, M_PI);
  const uint64_t id = rig.send(goal);
  std::optional<ArmStatus> done;
  for (int i = 0; i < 2000 && !done; ++i) {
    rig.step(pause(rng) * 1e-3);
    rig.clock.spend(std::chrono::milliseconds(late(rng)));  // the driver's next period is late
    for (const ArmStatus& s : rig.statuses)
      if (s.command_id == id &&
          (s.state == ArmStatus::State::Done || s.state == ArmStatus::State::Error))
        done = s;
  }
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->state, ArmStatus::State::Done) << done->reason;
  EXPECT_LT(star::positionDistance(done->tcp, goal), 0.001);
  ASSERT_GT(rig.setpoints.size(), 10u);
  const double period = 0.01;
  for (size_t i = 1; i < rig.setpoints.size(); ++i)
    for (size_t j = 0; j < 6; ++j)
      ASSERT_LE(std::fabs(rig.setpoints[i].positions[j] - rig.setpoints[i - 1].positions[j]),
                prob3ref::kMaxVelocity[j] * period * 1.05 + 1e-9)
          << "setpoint " << i << " joint " << j + 1;
  nlohmann::json fields;
  rig.driver->addResultFields(fields);
  EXPECT_GT(fields["late_cycles"].get<uint64_t>(), 10u) << fields.dump();
  EXPECT_EQ(fields["motions_done"], 1);
  EXPECT_EQ(rig.driver->state(), star::State::Running);
}

// --- star-deploy as a user runs it -------------------------------------------------------

struct ProcessRun {
  int exitCode = -1;
  std::string out, err;
  nlohmann::json result;  // the last line of stdout, parsed (discarded if it is none)
};

std::string lastLine(std::string text) {
  while (!text.empty() && text.back() == '\n') text.pop_back();
  const size_t nl = text.rfind('\n');
  return nl == std::string::npos ? text : text.substr(nl + 1);
}

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// star-deploy in a child process, stdout and stderr in files of their own. `act`, if given, is
// called while it runs (with the process and its stderr file); the run then gets 30 s.
ProcessRun starDeploy(const std::string& args, const std::string& tag,
                      const std::function<void(ChildProcess&, const std::string&)>& act = {}) {
  const std::string base = ::testing::TempDir() + "/faults_" + tag + "_" + std::to_string(getpid());
  const std::string cmd = std::string("exec env STAR_PLUGIN_PATH=") + STAR_BUILD_LIB_DIR +
                          " STAR_CFG_PATH=" STAR_SOURCE_DIR "/cfg:" STAR_SOURCE_DIR "/urdf " +
                          STAR_DEPLOY_BIN + " " + args + " >" + base + ".out 2>" + base + ".err";
  ProcessRun r;
  {
    ChildProcess p({"/bin/sh", "-c", cmd}, base + ".log");
    if (act) act(p, base + ".err");
    r.exitCode = p.wait(60s);
  }
  r.out = readFile(base + ".out");
  r.err = readFile(base + ".err");
  r.result = nlohmann::json::parse(lastLine(r.out), nullptr, false);
  return r;
}

bool waitForText(const std::string& file, const std::string& text, std::chrono::seconds bound) {
  const auto until = std::chrono::steady_clock::now() + bound;
  while (std::chrono::steady_clock::now() < until) {
    if (readFile(file).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

void expectResultLine(const ProcessRun& r, const std::string& result, const std::string& names) {
  ASSERT_TRUE(r.result.is_object()) << "no result line last on stdout:\n" << r.out << r.err;
  EXPECT_EQ(r.result["result"], result) << r.result.dump();
  EXPECT_THAT(r.result["reason"].get<std::string>(), HasSubstr(names)) << r.result.dump();
}

TEST(StarDeployResultLine, RefusedSetpointsOnTheRealtimeClockExit1WithTheResultLast) {
  for (int i = 0; i < 6; ++i) {
    const ProcessRun r =
        starDeploy(kProb3Sim + " --set ArmDriver.ArmInterface.RefuseSetpointsAfter=40" +
                       (i % 2 ? " --set ArmDriver.ArmInterface.TrackingGain=0.1" : ""),
                   "refuse" + std::to_string(i));
    EXPECT_EQ(r.exitCode, 1) << r.err;
    expectResultLine(r, "failed", "refused the setpoint");
    EXPECT_EQ(r.result["goals_reached"], 0) << r.result.dump();
    if (HasFailure()) return;
  }
}

TEST(StarDeployResultLine, SigintAndSigtermMidMotionExit130WithTheResultLast) {
  for (int sig : {SIGINT, SIGTERM}) {
    const ProcessRun r =
        starDeploy(kProb3Sim + " --set ToolInput.SpeedScale=0.2", "signal" + std::to_string(sig),
                   [sig](ChildProcess& p, const std::string& err) {
                     ASSERT_TRUE(waitForText(err, "waypoint", 20s));
                     kill(p.pid(), sig);
                   });
    EXPECT_EQ(r.exitCode, 130) << r.err;
    expectResultLine(r, "interrupted", sig == SIGINT ? "SIGINT" : "SIGTERM");
    EXPECT_EQ(r.result["goals_reached"], 0);
    EXPECT_THAT(r.result["error"].get<std::string>(), HasSubstr("unfinished"));
    EXPECT_EQ(r.result["final_joints"].size(), 6u);
    EXPECT_EQ(r.result["motions_done"], 0);
  }
}

// Without ToolInput the driver runs until stopped; its own fields are the result.
TEST(StarDeployResultLine, DeploymentWithoutToolInputReportsTheDriversFields) {
  const std::string deployment = writeTemp(
      "driver_only_deployment.xml",
      "<deployment name=\"driver_only\"><component name=\"ArmDriver\" library=\"arm_driver\" "
      "cfg=\"ArmDriver.xml\"/></deployment>\n");
  const ProcessRun r =
      starDeploy(deployment, "driver_only", [](ChildProcess& p, const std::string& err) {
        ASSERT_TRUE(waitForText(err, "started ArmDriver", 20s));
        kill(p.pid(), SIGTERM);
      });
  EXPECT_EQ(r.exitCode, 130) << r.err;
  expectResultLine(r, "interrupted", "stopped by SIGTERM");
  EXPECT_EQ(r.result["motions_done"], 0);
  EXPECT_EQ(r.result["motions_failed"], 0);
  EXPECT_TRUE(r.result.contains("late_cycles"));
}

TEST(StarDeployResultLine, NothingSubscribingToToolCommandIsAnErrorNamingTheTopic) {
  const std::string deployment =
      writeTemp("nobody_listens_deployment.xml",
                "<deployment name=\"nobody_listens\">\n"
                "<component name=\"ArmDriver\" library=\"arm_driver\" cfg=\"ArmDriver.xml\"/>\n"
                "<component name=\"ToolInput\" library=\"tool_input\" cfg=\"ToolInput.xml\">\n"
                "  <activity name=\"ToolInputCommandActivity\"><publishers>\n"
                "    <publisher name=\"tool_command\" topic=\"nowhere\"/>\n"
                "  </publishers></activity>\n"
                "</component>\n</deployment>\n");
  const ProcessRun r = starDeploy(deployment + " --clock simulated", "nobody_listens");
  EXPECT_EQ(r.exitCode, 1) << r.err;
  expectResultLine(r, "failed", "nothing subscribes to topic 'nowhere'");
  EXPECT_EQ(r.result["motions_done"], 0);  // nothing moved
  EXPECT_EQ(r.result["goals_reached"], 0);
}

TEST(StarDeployResultLine, ADoneRunEndsWithTheResultLast) {
  const ProcessRun r = starDeploy(kProb3Sim + " --clock simulated", "done");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  expectResultLine(r, "done", "every goal reached");
  EXPECT_EQ(r.result["goal_reached"], true);
  EXPECT_LT(r.result["max_path_deviation_m"].get<double>(), 0.001);
  EXPECT_LT(r.result["planned_max_path_deviation_m"].get<double>(), 0.001);
}

// --- star-deploy --record -----------------------------------------------------------------

// The CSV's rows: the header's names, then one vector of numbers per row (time, q1..qN) and the
// state (the quoted reason, last, is not read).
struct Recording {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<std::string> states;
};

Recording readRecording(const std::string& path, size_t joints) {
  Recording r;
  std::istringstream in(readFile(path));
  std::string line;
  if (!std::getline(in, line)) return r;
  std::istringstream h(line);
  for (std::string f; std::getline(h, f, ',');) r.header.push_back(f);
  while (std::getline(in, line)) {
    std::istringstream l(line);
    std::vector<double> v;
    std::string f;
    for (size_t i = 0; i <= joints && std::getline(l, f, ','); ++i) v.push_back(std::stod(f));
    std::getline(l, f, ',');
    r.rows.push_back(v);
    r.states.push_back(f);
  }
  return r;
}

TEST(StarDeployRecord, EveryDriverCycleIsARowFromTheStartToTheGoal) {
  const std::string csv = ::testing::TempDir() + "/record_" + std::to_string(getpid()) + ".csv";
  const ProcessRun r = starDeploy(kProb3Sim + " --clock simulated --record " + csv, "record");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Recording rec = readRecording(csv, 6);
  EXPECT_THAT(rec.header, ::testing::ElementsAre("time_s", "q1", "q2", "q3", "q4", "q5", "q6",
                                                 "state", "reason"));
  ASSERT_GT(rec.rows.size(), 100u);
  EXPECT_EQ(r.result["recorded_rows"], rec.rows.size()) << r.result.dump();
  EXPECT_EQ(r.result["recorded_dropped"], 0) << r.result.dump();
  // One row per 10 ms period, none missing, none twice.
  for (size_t i = 1; i < rec.rows.size(); ++i)
    ASSERT_NEAR(rec.rows[i][0] - rec.rows[i - 1][0], 0.01, 1e-6) << "row " << i;
  // From the start the cfg gives to the joints the run ended at.
  const std::vector<double> start = {0, 0.3, 1.3, 0, 1.5415927, 0};
  for (size_t j = 0; j < 6; ++j) {
    EXPECT_NEAR(rec.rows.front()[j + 1], start[j], 1e-6);
    EXPECT_NEAR(rec.rows.back()[j + 1], r.result["final_joints"][j].get<double>(), 1e-4);
  }
  EXPECT_EQ(rec.states.front(), "idle");
  EXPECT_NE(std::find(rec.states.begin(), rec.states.end(), "moving"), rec.states.end());
}

TEST(StarDeployRecord, AFileThatCannotBeWrittenIsRefusedBeforeAnythingStarts) {
  const ProcessRun r =
      starDeploy(kProb3Sim + " --clock simulated --record /nonexistent-folder/run.csv", "norecord");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("cannot write '/nonexistent-folder/run.csv'"));
  EXPECT_THAT(r.err, HasSubstr("nothing was started"));
}

}  // namespace
