// star-deploy as a user runs it: exit codes, output, --set, signals.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <nlohmann/json.hpp>

#include "ChildProcess.hpp"
#include "TestSupport.hpp"
#include "star/Deployment.hpp"

namespace {

using ::testing::HasSubstr;
using ::testing::Not;

struct DeployRun {
  int exitCode = -1;
  std::string out;         // stdout and stderr
  std::string stdoutText;  // alone: the result line is its last line
};

// The last line of `text` (without its newline).
std::string lastLine(const std::string& text) {
  std::string t = text;
  while (!t.empty() && t.back() == '\n') t.pop_back();
  const size_t nl = t.rfind('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

// The result line: the last line of stdout, a JSON object with result and reason.
nlohmann::json resultOf(const DeployRun& r) {
  const auto j = nlohmann::json::parse(lastLine(r.stdoutText), nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("result") || !j.contains("reason")) {
    ADD_FAILURE() << "the last line of stdout is no result line:\n" << r.stdoutText;
    return nlohmann::json::object();
  }
  return j;
}

std::string env() {
  return std::string("STAR_PLUGIN_PATH=") + STAR_BUILD_LIB_DIR + ":" + STAR_TEST_PLUGIN_DIR +
         " STAR_CFG_PATH=" + STAR_SOURCE_DIR + "/cfg:" + ::testing::TempDir() + " ";
}

DeployRun deploy(const std::string& args) {
  const std::string err = ::testing::TempDir() + "/star_deploy_stderr_" + std::to_string(getpid());
  const std::string cmd = env() + STAR_DEPLOY_BIN + " " + args + " 2>" + err;
  DeployRun r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.stdoutText.append(buf.data(), n);
  const int status = pclose(p);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream e(err);
  r.out = std::string((std::istreambuf_iterator<char>(e)), std::istreambuf_iterator<char>()) +
          r.stdoutText;
  return r;
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// Files named after the running test: ctest runs tests in parallel.
std::string behaviourDeployment(const std::string& props) {
  const std::string tag = ::testing::UnitTest::GetInstance()->current_test_info()->name() +
                          std::to_string(std::hash<std::string>{}(props));
  writeTemp("Behaviour_" + tag + ".xml",
            "<component name=\"B\"><activity name=\"BehaviourActivity\"><properties>" + props +
                "</properties></activity></component>");
  return writeTemp("behaviour_" + tag + "_deployment.xml",
                   "<deployment name=\"behaviour\"><component name=\"B\" "
                   "library=\"startest_behaviour_component\" cfg=\"Behaviour_" +
                       tag + ".xml\"/></deployment>");
}

TEST(StarDeploy, ExampleRunsAndPrintsItsResultLast) {
  DeployRun r =
      deploy(std::string(STAR_SOURCE_DIR) + "/cfg/deployments/example.xml --clock simulated");
  EXPECT_EQ(r.exitCode, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("[Ticker.TickActivity] tick 5 of 5"));
  EXPECT_THAT(r.out, HasSubstr("[Printer.PrintActivity] received tick 5"));
  EXPECT_EQ(lastLine(r.stdoutText),
            "{\"result\":\"done\",\"reason\":\"received 5 ticks, the last was 5\","
            "\"last_sequence\":5,\"ticks_received\":5}");
}

TEST(StarDeploy, SetOverridesAreApplied) {
  DeployRun r =
      deploy(std::string(STAR_SOURCE_DIR) +
             "/cfg/deployments/example.xml --clock simulated --set Ticker.TickActivity.Count=2 "
             "--set Printer.PrintActivity.Expect=2");
  EXPECT_EQ(r.exitCode, 0) << r.out;
  EXPECT_EQ(resultOf(r)["ticks_received"], 2);
}

TEST(StarDeploy, BadOverrideStopsBeforeAnythingStarts) {
  for (const char* set : {"Ticker.TickActivity.Count=many", "Ticker.TickActivity.Period=inf",
                          "Nobody.X=1", "Ticker.NoActivity.Count=1", "no-equals"}) {
    DeployRun r =
        deploy(std::string(STAR_SOURCE_DIR) + "/cfg/deployments/example.xml --set " + set);
    EXPECT_EQ(r.exitCode, 2) << set << "\n" << r.out;
    EXPECT_THAT(r.out, Not(HasSubstr("[deployment] started"))) << set;
  }
  DeployRun r = deploy(std::string(STAR_SOURCE_DIR) +
                       "/cfg/deployments/example.xml --set Ticker.TickActivity.Count=many");
  EXPECT_THAT(r.out, HasSubstr("--set Ticker.TickActivity.Count=many"));
  EXPECT_THAT(r.out, HasSubstr("'Count'"));
  EXPECT_THAT(r.out, HasSubstr("nothing was started"));
}

// A deployment says how it differs from the shipped cfg files: here the count, the period and
// the topic both ports use (the subscriber keeps its semantics from Printer.xml).
TEST(StarDeploy, ADeploymentLaysItsChangesOverTheCfgFiles) {
  const std::string file = writeTemp(
      "layered_deployment.xml",
      "<deployment name=\"layered\">\n"
      "<component name=\"Ticker\" library=\"example_ticker\" cfg=\"examples/Ticker.xml\">\n"
      "  <activity name=\"TickActivity\">\n"
      "    <properties><property name=\"Count\">3</property></properties>\n"
      "    <publishers><publisher name=\"ticks\" topic=\"other/ticks\"/></publishers>\n"
      "  </activity>\n"
      "</component>\n"
      "<component name=\"Printer\" library=\"example_printer\" cfg=\"examples/Printer.xml\">\n"
      "  <activity name=\"PrintActivity\">\n"
      "    <properties><property name=\"Expect\">3</property></properties>\n"
      "    <subscribers><subscriber name=\"ticks\" topic=\"other/ticks\"/></subscribers>\n"
      "  </activity>\n"
      "</component>\n"
      "</deployment>\n");
  DeployRun r = deploy(file + " --clock simulated --set Ticker.TickActivity.Period=0.1");
  EXPECT_EQ(r.exitCode, 0) << r.out;
  EXPECT_EQ(resultOf(r)["ticks_received"], 3);
  EXPECT_THAT(r.out, HasSubstr("with the changes at " + file + ":2"));
  EXPECT_THAT(r.out, HasSubstr("with the changes at " + file + ":8"));
}

TEST(StarDeploy, ErrorsInADeploymentsChangesNameItsFileAndLine) {
  struct Case {
    const char* layer;
    const char* expected;
  };
  int n = 0;
  for (const Case& c :
       {Case{"<activity name=\"TickActivity\"><properties>\n"
             "<property name=\"Nope\">1</property></properties></activity>",
             "unknown property 'Nope'"},
        Case{"<activity name=\"TickActivity\"><properties>\n"
             "<property name=\"Count\">many</property></properties></activity>",
             "property 'Count'"},
        Case{"<activity name=\"TickActivity\"><publishers>\n"
             "<publisher name=\"ticks\" transport=\"carrier_pigeon\"/></publishers></activity>",
             "carrier_pigeon"},
        Case{"<activity name=\"NoSuchActivity\">\n<properties/></activity>", "NoSuchActivity"},
        Case{"\n<wiring/>", "unknown element <wiring>"}}) {
    const std::string file =
        writeTemp("bad_layer_" + std::to_string(n++) + "_deployment.xml",
                  std::string("<deployment name=\"bad\">\n<component name=\"Ticker\" "
                              "library=\"example_ticker\" cfg=\"examples/Ticker.xml\">") +
                      c.layer + "</component>\n</deployment>\n");
    DeployRun r = deploy(file + " --clock simulated");
    EXPECT_EQ(r.exitCode, 2) << c.layer << "\n" << r.out;
    EXPECT_THAT(r.out, HasSubstr(c.expected)) << c.layer;
    EXPECT_THAT(r.out, HasSubstr(file + ":")) << c.layer;
    EXPECT_THAT(r.out, Not(HasSubstr("[deployment] started"))) << c.layer;
  }
}

// A deployment's <transport> element: what cannot be used is named with its file and line, and
// nothing is configured (the dds tests check a transport's properties, DomainId's bounds).
TEST(StarDeploy, ATransportElementThatCannotBeUsedNamesItsFileAndLine) {
  struct Case {
    const char* transports;
    const char* expected;
  };
  int n = 0;
  for (const Case& c :
       {Case{"<transport name=\"carrier_pigeon\"/>", ":2: transport 'carrier_pigeon': "},
        Case{"<transport/>", ":2: "},
        Case{"<transport name=\"inprocess\"><wire/></transport>",
             ":2: unknown element <wire> in <transport>, expected <property>"},
        Case{"<transport name=\"inprocess\">\n<property name=\"Hops\">2</property>"
             "</transport>",
             ":3: unknown property 'Hops' of transport 'inprocess' (known: (none))"},
        Case{"<transport name=\"x\"/>\n<transport name=\"x\"/>",
             ":3: transport 'x' is configured twice"}}) {
    const std::string file =
        writeTemp("bad_transport_" + std::to_string(n++) + "_deployment.xml",
                  std::string("<deployment name=\"bad\">\n") + c.transports +
                      "\n<component name=\"Ticker\" library=\"example_ticker\" "
                      "cfg=\"examples/Ticker.xml\"/>\n</deployment>\n");
    DeployRun r = deploy(file + " --clock simulated");
    EXPECT_EQ(r.exitCode, 2) << c.transports << "\n" << r.out;
    EXPECT_THAT(r.out, HasSubstr(file + c.expected)) << r.out;
    EXPECT_THAT(r.out, Not(HasSubstr("[deployment] configured"))) << c.transports;
  }
}

// SIGHUP while running: a changed functionality is swapped (the greeting changes), a changed
// activity property is reported as needing a restart, and a broken cfg is refused while the
// deployment runs on.
TEST(StarDeploy, SighupSwapsChangedFunctionalitiesAndReportsTheRest) {
  auto cfgText = [](const std::string& greeting, const std::string& period) {
    return "<component name=\"B\"><activity name=\"BehaviourActivity\"><properties>"
           "<property name=\"DoneAfter\">600</property><property name=\"Period\">" +
           period +
           "</property></properties><functionalities><functionality name=\"Greeter\">"
           "<property name=\"Greeting\">" +
           greeting + "</property></functionality></functionalities></activity></component>\n";
  };
  const std::string cfg = writeTemp("Reload_B.xml", cfgText("hello", "0.01"));
  const std::string deployment = writeTemp(
      "reload_deployment.xml",
      "<deployment name=\"reload\"><component name=\"B\" library=\"startest_behaviour_component\" "
      "cfg=\"Reload_B.xml\"/></deployment>\n");
  startest::ChildProcess run(
      {"/bin/sh", "-c", "exec env " + env() + STAR_DEPLOY_BIN + " " + deployment},
      ::testing::TempDir() + "/reload_run.log");
  auto waitFor = [&](const std::string& text) {
    return run.waitForOutput(text, std::chrono::seconds(5));
  };
  ASSERT_TRUE(waitFor("greets: hello, B")) << run.output();
  std::ofstream(cfg) << cfgText("ciao", "0.02");
  ASSERT_EQ(kill(run.pid(), SIGHUP), 0);
  EXPECT_TRUE(waitFor("greets: ciao, B")) << run.output();
  EXPECT_TRUE(waitFor("restart to apply): B.BehaviourActivity: properties")) << run.output();
  std::ofstream(cfg) << "<component name=\"B\">\n<activity";
  ASSERT_EQ(kill(run.pid(), SIGHUP), 0);
  EXPECT_TRUE(waitFor("reload refused, the deployment runs on unchanged")) << run.output();
  EXPECT_TRUE(waitFor("Reload_B.xml:2: malformed XML")) << run.output();
  std::ofstream(deployment) << "<deployment name=\"reload\"><component name=\"B\" "
                               "library=\"example_ticker\" cfg=\"Reload_B.xml\"/></deployment>";
  ASSERT_EQ(kill(run.pid(), SIGHUP), 0);
  EXPECT_TRUE(waitFor("libraries or cfg files changed; that needs a restart")) << run.output();
  EXPECT_EQ(run.wait(std::chrono::seconds(20)), 0) << run.output();  // DoneAfter, at 10 ms
  EXPECT_THAT(run.output(), HasSubstr("\"ok\":true"));
}

TEST(StarDeploy, UsageAndFileErrorsExit2) {
  EXPECT_EQ(deploy("").exitCode, 2);
  EXPECT_EQ(deploy("--clock sundial x.xml").exitCode, 2);
  DeployRun missing = deploy("/nonexistent/deployment.xml");
  EXPECT_EQ(missing.exitCode, 2);
  EXPECT_THAT(missing.out, HasSubstr("/nonexistent/deployment.xml"));
  const std::string bad =
      writeTemp("bad_deployment.xml", "<deployment>\n<component name=\"X\"/>\n</deployment>");
  DeployRun r = deploy(bad);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_THAT(r.out, HasSubstr(bad + ":2"));
  EXPECT_THAT(r.out, HasSubstr("library"));
  const std::string noLib = writeTemp(
      "nolib_deployment.xml",
      "<deployment>\n<component name=\"X\" library=\"not_there\" cfg=\"x.xml\"/>\n</deployment>");
  DeployRun r2 = deploy(noLib);
  EXPECT_EQ(r2.exitCode, 2);
  EXPECT_THAT(r2.out, HasSubstr("libnot_there.so not found"));
}

TEST(StarDeploy, ComponentFailureExits1) {
  DeployRun r = deploy(behaviourDeployment("<property name=\"FailAfter\">3</property>") +
                       " --clock simulated");
  EXPECT_EQ(r.exitCode, 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("B.BehaviourActivity"));
  EXPECT_THAT(r.out, HasSubstr("failing on purpose after 3 cycles"));
  const auto result = resultOf(r);
  EXPECT_EQ(result["result"], "failed");
  EXPECT_THAT(
      result["reason"].get<std::string>(),
      HasSubstr("B.BehaviourActivity: updateHook failed: failing on purpose after 3 cycles"));
}

TEST(StarDeploy, DoneWithSuccessOrFailureSetsTheExitCode) {
  DeployRun ok = deploy(behaviourDeployment("<property name=\"DoneAfter\">5</property>") +
                        " --clock simulated");
  EXPECT_EQ(ok.exitCode, 0) << ok.out;
  EXPECT_EQ(resultOf(ok)["result"], "done");
  EXPECT_EQ(resultOf(ok)["ok"], true);
  DeployRun notOk = deploy(behaviourDeployment("<property name=\"DoneAfter\">5</property>"
                                               "<property name=\"DoneSuccess\">false</property>") +
                           " --clock simulated");
  EXPECT_EQ(notOk.exitCode, 1) << notOk.out;
  EXPECT_EQ(resultOf(notOk)["result"], "failed");
  EXPECT_EQ(resultOf(notOk)["ok"], false);
  EXPECT_THAT(resultOf(notOk)["reason"].get<std::string>(),
              HasSubstr("done unsuccessfully on purpose"));
}

TEST(StarDeploy, HangWhileStoppingExits3) {
  DeployRun r = deploy(behaviourDeployment("<property name=\"DoneAfter\">1</property>"
                                           "<property name=\"HangInQuit\">5</property>") +
                       " --stop-timeout 0.3");
  EXPECT_EQ(r.exitCode, 3) << r.out;
  EXPECT_THAT(r.out, HasSubstr("did not finish within 300 ms"));
  // Still one result line, last: a timeout, naming the hung thread and how the run had ended.
  const auto result = resultOf(r);
  EXPECT_EQ(result["result"], "timeout");
  EXPECT_THAT(result["reason"].get<std::string>(), HasSubstr("B.BehaviourActivity"));
  EXPECT_THAT(result["reason"].get<std::string>(), HasSubstr("did not finish within 300 ms"));
  EXPECT_THAT(result["reason"].get<std::string>(), HasSubstr("done on purpose"));
  EXPECT_FALSE(result.contains("ok"));  // the hung component adds nothing
}

// SIGINT and SIGTERM: a clean stop, exit 130, and the result line "interrupted" last on stdout.
TEST(StarDeploy, SigintAndSigtermStopCleanlyWithExit130AndAResultLine) {
  const std::string file = behaviourDeployment("");  // runs until stopped
  for (int sig : {SIGINT, SIGTERM}) {
    const std::string out = ::testing::TempDir() + "/sig_" + std::to_string(sig) + ".out";
    startest::ChildProcess run(
        {"/bin/sh", "-c", "exec env " + env() + STAR_DEPLOY_BIN + " " + file + " >" + out},
        ::testing::TempDir() + "/sig_" + std::to_string(sig) + ".log");
    ASSERT_TRUE(run.waitForOutput("started B", std::chrono::seconds(10))) << run.output();
    ASSERT_EQ(kill(run.pid(), sig), 0);
    EXPECT_EQ(run.wait(std::chrono::seconds(10)), 130) << run.output();
    DeployRun r;
    std::ifstream f(out);
    r.stdoutText =
        std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const auto result = resultOf(r);
    EXPECT_EQ(result["result"], "interrupted");
    EXPECT_EQ(result["reason"], sig == SIGINT ? "stopped by SIGINT" : "stopped by SIGTERM");
  }
}

// A signal while the deployment is still being configured (the first component's configuration
// takes 2 s) ends the run there: the second component is never configured, nothing starts, and
// the result line says so, with 130.
TEST(StarDeploy, ASignalWhileConfiguringEndsTheRunBeforeAnythingStarts) {
  const std::string slow =
      writeTemp("SlowBehaviour.xml",
                "<component name=\"B\"><activity name=\"BehaviourActivity\"><properties><property "
                "name=\"SlowInit\">2</property></properties></activity></component>");
  const std::string file = writeTemp(
      "slow_configure_deployment.xml",
      "<deployment name=\"slow\"><component name=\"B\" library=\"startest_behaviour_component\" "
      "cfg=\"SlowBehaviour.xml\"/><component name=\"C\" "
      "library=\"startest_behaviour_component\" cfg=\"SlowBehaviour.xml\"/></deployment>");
  const std::string out = ::testing::TempDir() + "/slow_configure.out";
  startest::ChildProcess run(
      {"/bin/sh", "-c", "exec env " + env() + STAR_DEPLOY_BIN + " " + file + " >" + out},
      ::testing::TempDir() + "/slow_configure.log");
  ASSERT_TRUE(run.waitForOutput("configuring slowly", std::chrono::seconds(10))) << run.output();
  ASSERT_EQ(kill(run.pid(), SIGTERM), 0);
  EXPECT_EQ(run.wait(std::chrono::seconds(10)), 130) << run.output();
  EXPECT_THAT(run.output(), Not(HasSubstr("configured C")));
  EXPECT_THAT(run.output(), Not(HasSubstr("started B")));
  DeployRun r;
  std::ifstream f(out);
  r.stdoutText = std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto result = resultOf(r);
  EXPECT_EQ(result["result"], "interrupted");
  EXPECT_THAT(result["reason"].get<std::string>(),
              HasSubstr("while configuring: nothing was started"));
}

// No thread to be had (an address-space limit, as `ulimit -v` sets): star-deploy's start fails
// naming the activity, what had started is stopped again, and the run ends with its result
// line, not an abort. The limit is searched from low to high until a run gets that far (below
// it the libraries do not load, above it every thread fits), each run a fresh star-deploy.
TEST(StarDeploy, NoThreadForAnActivityIsAFailedStartWithItsResultLine) {
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "a sanitizer's runtime reserves more address space than any ulimit -v under "
                  "which a thread can fail to start (the plain build runs this test)";
#endif
  // A run that gets all its threads ends by itself: B reports done after 3 cycles.
  for (const char* name : {"B", "C"})
    writeTemp(std::string("Done") + name + "3.xml",
              std::string("<component name=\"") + name +
                  "\"><activity name=\"BehaviourActivity\"><properties><property "
                  "name=\"DoneAfter\">3</property></properties></activity></component>");
  const std::string file = writeTemp(
      "no_thread_deployment.xml",
      "<deployment name=\"t\"><component name=\"B\" library=\"startest_behaviour_component\" "
      "cfg=\"DoneB3.xml\"/><component name=\"C\" library=\"startest_behaviour_component\" "
      "cfg=\"DoneC3.xml\"/></deployment>");
  bool reached = false;
  for (int mib = 8; mib <= 200 && !reached; mib += 2) {
    const std::string out = ::testing::TempDir() + "/no_thread.out";
    const std::string err = ::testing::TempDir() + "/no_thread.err";
    const std::string cmd = "ulimit -v " + std::to_string(mib * 1024) + "; exec timeout 20 env " +
                            env() + STAR_DEPLOY_BIN + " " + file + " --clock simulated >" + out +
                            " 2>" + err;
    const int status = std::system(("/bin/sh -c '" + cmd + "'").c_str());
    DeployRun r;
    std::ifstream o(out), e(err);
    r.stdoutText =
        std::string((std::istreambuf_iterator<char>(o)), std::istreambuf_iterator<char>());
    const std::string stderrText((std::istreambuf_iterator<char>(e)),
                                 std::istreambuf_iterator<char>());
    // `timeout` reports a child killed by SIGABRT as 134: no limit may end in an abort.
    ASSERT_FALSE(WIFSIGNALED(status)) << mib << " MiB: killed by a signal\n" << stderrText;
    ASSERT_NE(WEXITSTATUS(status), 128 + SIGABRT) << mib << " MiB: aborted\n" << stderrText;
    // Wanted: B's thread was made (and stopped again), C's could not be.
    if (stderrText.find("C.BehaviourActivity: cannot start its thread") == std::string::npos)
      continue;
    reached = true;
    EXPECT_EQ(WEXITSTATUS(status), 1) << stderrText;
    const auto result = resultOf(r);
    EXPECT_EQ(result["result"], "failed") << r.stdoutText;
    EXPECT_THAT(result["reason"].get<std::string>(), HasSubstr("cannot start its thread"));
  }
  EXPECT_TRUE(reached) << "no address-space limit let B start and C not";
}

// On the simulated clock a run ends the same every time: once B reports the deployment done
// (after 50 cycles), time stands still, so C, which would run on until stopped, has run exactly
// as many cycles in each of 20 runs. C's period (7 ms) never meets B's (10 ms) at the end: of
// two activities due at the very instant the run ends, which runs first is the threads' race.
TEST(StarDeploy, ASimulatedRunEndsTheSameEveryTime) {
  const std::string b =
      writeTemp("DoneB.xml",
                "<component name=\"B\"><activity name=\"BehaviourActivity\"><properties><property "
                "name=\"DoneAfter\">50</property></properties></activity></component>");
  const std::string c =
      writeTemp("OnC.xml",
                "<component name=\"C\"><activity name=\"BehaviourActivity\"><properties><property "
                "name=\"Period\">0.007</property></properties></activity></component>");
  const std::string file =
      writeTemp("repeatable_deployment.xml",
                "<deployment name=\"repeatable\"><component name=\"B\" "
                "library=\"startest_behaviour_component\" cfg=\"DoneB.xml\"/><component name=\"C\" "
                "library=\"startest_behaviour_component\" cfg=\"OnC.xml\"/></deployment>");
  std::string first;
  for (int i = 0; i < 20; ++i) {
    const DeployRun r = deploy(file + " --clock simulated");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    const std::string line = lastLine(r.stdoutText);
    if (i == 0) {
      first = line;
      EXPECT_THAT(line, HasSubstr("\"B_cycles\":51"));
    }
    EXPECT_EQ(line, first) << "run " << i + 1;
  }
}

}  // namespace
