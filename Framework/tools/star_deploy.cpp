// star-deploy: loads a deployment into this process, runs it, stops it cleanly.
// Exit codes: 0 finished successfully; 1 finished unsuccessfully, a component failed or timed
// out; 2 usage, deployment or cfg error (nothing was started); 3 a thread hung while stopping;
// 130 interrupted by SIGINT or SIGTERM. Every run that started components ends with one JSON
// line on stdout, its last: result (done, failed, interrupted, timeout), reason, and what the
// components add (Deployment::resultLine). SIGHUP reloads the cfg files: changed
// functionalities (plugin or properties) are swapped at run time, anything else is reported as
// needing a restart.
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <functional>
#include <iostream>
#include <optional>
#include <system_error>
#include <thread>

#include "star/Deployment.hpp"
#include "star/Property.hpp"

namespace {

// Signals are taken by one thread with sigtimedwait, never by a handler, so that stopping
// runs as ordinary code.
// SIGHUP reloads the cfg files (onHangup), as daemons do.
class SignalWatcher {
 public:
  SignalWatcher(star::Runtime& rt, std::function<void()> onHangup) {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    sigaddset(&set_, SIGHUP);
    thread_ = std::thread([this, &rt, onHangup = std::move(onHangup)] {
      const timespec tick{0, 100'000'000};
      while (!quit_.load()) {
        const int sig = sigtimedwait(&set_, nullptr, &tick);
        if (sig == SIGHUP) onHangup();
        if (sig == SIGINT || sig == SIGTERM) {
          rt.requestStop(sig == SIGINT ? "SIGINT" : "SIGTERM");
          return;
        }
      }
    });
  }
  ~SignalWatcher() {
    quit_.store(true);
    thread_.join();
  }
  // Must run before any other thread exists, so that all inherit the mask.
  static void blockSignals() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
  }

 private:
  sigset_t set_{};
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

// What the command line asks for.
struct Options {
  std::string deploymentFile, clockName = "realtime", logLevel = "info";
  std::vector<std::string> sets;
  double stopBound = 3.0;  // s
  std::string record;      // --record FILE.csv; empty: no recording
};

// --stop-timeout is read as a property would be (CLI::PositiveNumber let "nan" through, and a
// successful run then ended "timeout"); at most an hour, which the bound in milliseconds holds.
CLI::Validator stopSeconds() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        if (star::Status s = star::PropertyCodec<double>::parse(text, v); !s) return s.message();
        if (!(v >= 0.001 && v <= 3600)) return "must be within 0.001 .. 3600 s, got " + text;
        return std::string();
      },
      "SECONDS (0.001 .. 3600)");
}

// Fills `o`; returns the exit code if the program ends here (0 after --help, 2 on a usage
// error), nothing if it goes on.
std::optional<int> parseCommandLine(int argc, char** argv, Options& o) {
  CLI::App app{"Runs a STAR deployment: loads its components, applies their cfg, starts them."};
  app.add_option("deployment", o.deploymentFile, "deployment XML file")->required();
  app.add_option("--set", o.sets,
                 "override a property: Component.Property=VALUE or "
                 "Component.Activity.Property=VALUE or "
                 "Component.Functionality.Property=VALUE");
  app.add_option("--clock", o.clockName, "realtime, or simulated (as fast as possible)")
      ->check(CLI::IsMember({"realtime", "simulated"}));
  app.add_option("--log-level", o.logLevel, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  app.add_option("--stop-timeout", o.stopBound, "seconds to wait for each thread when stopping")
      ->check(stopSeconds());
  app.add_option("--record", o.record,
                 "write the measured joints of every driver cycle (joint_state: time, q1..qN, "
                 "and arm_status: the driver's state and reason) to this CSV file")
      ->type_name("FILE.csv");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return std::nullopt;
}

// The --set overrides, or nothing once the first wrong one is named on stderr.
std::optional<std::vector<star::Override>> parseOverrides(const std::vector<std::string>& sets) {
  std::vector<star::Override> overrides;
  for (const std::string& s : sets) {
    auto o = star::parseOverride(s);
    if (!o) {
      std::cerr << "star-deploy: " << o.message() << "\n";
      return std::nullopt;
    }
    overrides.push_back(o.value());
  }
  return overrides;
}

// --record: the component that writes joint_state and arm_status to the file, added to the
// deployment as if its file named it. star-deploy knows it by its library's name only: the
// framework stays apart from the messages it records (docs/application.md, recording).
bool addRecorder(star::DeploymentSpec& spec, std::vector<star::Override>& overrides,
                 const std::string& file) {
  const std::string name = "JointRecorder";
  for (const auto& e : spec.components)
    if (e.name == name) {
      std::cerr << "star-deploy: --record: the deployment already has a component named " << name
                << "\n";
      return false;
    }
  star::DeploymentSpec::Entry e;
  e.name = name;
  e.library = "joint_recorder";
  e.cfg = "JointRecorder.xml";
  e.source = star::Source{"star-deploy --record", 0};
  spec.components.push_back(e);
  overrides.push_back({name, {"RecordActivity", "File"}, file, "--record " + file});
  return true;
}

// SIGHUP. Before the deployment has started there is nothing running to reload into.
void reloadOnHangup(star::Deployment& deployment, bool started, const std::string& file,
                    const star::Logger& log) {
  if (!started) {
    log->warn("SIGHUP while configuring: ignored (a reload needs a running deployment)");
    return;
  }
  log->info("SIGHUP: reading {} and its cfg files again", file);
  std::vector<std::string> needRestart;
  if (star::Status s = deployment.reload(needRestart); !s)
    log->error("reload refused, the deployment runs on unchanged: {}", s.message());
  else
    log->info("reload done");
  for (const std::string& what : needRestart)
    log->warn("changed, but read at start only (restart to apply): {}", what);
}

// The result line is the last thing on stdout; logs go to stderr.
void printResult(star::Deployment& deployment, const star::DeploymentOutcome& outcome,
                 const star::Status& stopped) {
  std::cout << deployment.resultLine(outcome, stopped) << std::endl;
}

// The exit code of a run that ended with `outcome` and stopped cleanly, with a log line why.
int exitCode(const star::DeploymentOutcome& outcome, const star::Logger& log) {
  using Kind = star::DeploymentOutcome::Kind;
  switch (outcome.kind) {
    case Kind::Done:
      log->info("{} reports the deployment done ({})", outcome.who,
                outcome.success ? "success" : "failure");
      return outcome.success ? 0 : 1;
    case Kind::Failed:
      log->error("{} failed: {}", outcome.who, outcome.message);
      return 1;
    case Kind::Timeout:
      log->error("{} timed out: {}", outcome.who, outcome.message);
      return 1;
    case Kind::StopRequested:
      log->info("stopped on {}", outcome.message);
      return 130;
  }
  return 1;
}

// Configures and starts the deployment, waits for its outcome and stops it: the exit code.
// `started` tells the signal watcher that a SIGHUP may reload from now on.
int runDeployment(star::Runtime& runtime, star::Deployment& deployment,
                  const star::DeploymentSpec& spec, const std::vector<star::Override>& overrides,
                  std::atomic<bool>& started, double stopBound, const star::Logger& log) {
  const star::Status loaded = deployment.load(spec, overrides);
  if (const auto interrupted = runtime.outcome()) {
    log->info("stopped on {} while configuring: nothing was started", interrupted->message);
    printResult(deployment,
                {interrupted->kind, false, interrupted->who,
                 interrupted->message + " while configuring: nothing was started"},
                star::Status::Ok());
    // A signal, or a failure reported meanwhile (a transport that must not go on).
    return interrupted->kind == star::DeploymentOutcome::Kind::StopRequested ? 130 : 1;
  }
  if (!loaded) {
    std::cerr << "star-deploy: " << loaded.message() << "\n";
    std::cerr << "star-deploy: nothing was started\n";
    return 2;
  }
  started.store(true);
  if (star::Status s = deployment.start(); !s) {
    std::cerr << "star-deploy: start failed: " << s.message() << "\n";
    // Some components may have run: they were stopped, and report what they did.
    printResult(deployment,
                {star::DeploymentOutcome::Kind::Failed, false, "star-deploy",
                 "start failed: " + s.message()},
                star::Status::Ok());
    return 1;
  }
  const star::DeploymentOutcome outcome = runtime.waitForOutcome();
  const star::Status stopped =
      deployment.stop(std::chrono::milliseconds(static_cast<int64_t>(stopBound * 1000)));
  if (!stopped) {
    log->error("stop did not complete: {}", stopped.message());
    printResult(deployment, outcome, stopped);
    std::fflush(nullptr);
    // A hung thread still references the components: leave without destroying them.
    std::_Exit(3);
  }
  const int code = exitCode(outcome, log);
  printResult(deployment, outcome, stopped);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  SignalWatcher::blockSignals();
  Options o;
  if (const std::optional<int> done = parseCommandLine(argc, argv, o)) return *done;
  star::setLogLevel(o.logLevel);
  auto log = star::makeLogger("star-deploy");
  auto overrides = parseOverrides(o.sets);
  if (!overrides) return 2;
  auto spec = star::parseDeployment(o.deploymentFile);
  if (!spec) {
    std::cerr << "star-deploy: " << spec.message() << "\n";
    return 2;
  }
  if (!o.record.empty() && !addRecorder(spec.value(), *overrides, o.record)) return 2;
  star::RealtimeClock realtime;
  star::SimulatedClock simulated;
  star::Clock& clock = o.clockName == "simulated" ? static_cast<star::Clock&>(simulated) : realtime;
  star::Runtime runtime(clock);
  star::Deployment deployment(runtime);
  log->info("deployment '{}' ({}), {} clock", spec->name, o.deploymentFile, clock.name());
  // Signals are watched from here on: one during the configuration (a big scene can take
  // seconds) ends the run before anything connects or starts.
  std::atomic<bool> started{false};
  // Out of threads or address space before anything started: said, not an abort.
  std::optional<SignalWatcher> watcher;
  try {
    watcher.emplace(runtime,
                    [&] { reloadOnHangup(deployment, started.load(), o.deploymentFile, log); });
  } catch (const std::system_error& e) {
    std::cerr << "star-deploy: cannot start the thread that watches signals: " << e.what()
              << "\nstar-deploy: nothing was started\n";
    return 2;
  }
  return runDeployment(runtime, deployment, spec.value(), *overrides, started, o.stopBound, log);
}
