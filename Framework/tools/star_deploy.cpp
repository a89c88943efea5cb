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

}  // namespace

int main(int argc, char** argv) {
  SignalWatcher::blockSignals();
  CLI::App app{"Runs a STAR deployment: loads its components, applies their cfg, starts them."};
  std::string deploymentFile, clockName = "realtime", logLevel = "info";
  std::vector<std::string> sets;
  double stopBound = 3.0;
  app.add_option("deployment", deploymentFile, "deployment XML file")->required();
  app.add_option("--set", sets,
                 "override a property: Component.Property=VALUE or "
                 "Component.Activity.Property=VALUE or "
                 "Component.Functionality.Property=VALUE");
  app.add_option("--clock", clockName, "realtime, or simulated (as fast as possible)")
      ->check(CLI::IsMember({"realtime", "simulated"}));
  app.add_option("--log-level", logLevel, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  // Read as a property would be (CLI::PositiveNumber let "nan" through, and a successful run
  // then ended "timeout"); at most an hour, which the bound in milliseconds holds.
  const CLI::Validator stopSeconds(
      [](std::string& text) -> std::string {
        double v = 0;
        if (star::Status s = star::PropertyCodec<double>::parse(text, v); !s) return s.message();
        if (!(v >= 0.001 && v <= 3600)) return "must be within 0.001 .. 3600 s, got " + text;
        return std::string();
      },
      "SECONDS (0.001 .. 3600)");
  app.add_option("--stop-timeout", stopBound, "seconds to wait for each thread when stopping")
      ->check(stopSeconds);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  star::setLogLevel(logLevel);
  auto log = star::makeLogger("star-deploy");

  std::vector<star::Override> overrides;
  for (const std::string& s : sets) {
    auto o = star::parseOverride(s);
    if (!o) {
      std::cerr << "star-deploy: " << o.message() << "\n";
      return 2;
    }
    overrides.push_back(o.value());
  }
  auto spec = star::parseDeployment(deploymentFile);
  if (!spec) {
    std::cerr << "star-deploy: " << spec.message() << "\n";
    return 2;
  }

  star::RealtimeClock realtime;
  star::SimulatedClock simulated;
  star::Clock& clock = clockName == "simulated" ? static_cast<star::Clock&>(simulated) : realtime;
  star::Runtime runtime(clock);
  star::Deployment deployment(runtime);
  log->info("deployment '{}' ({}), {} clock", spec->name, deploymentFile, clock.name());
  // Signals are watched from here on: one during the configuration (a big scene can take
  // seconds) ends the run before anything connects or starts.
  std::atomic<bool> started{false};
  auto onHangup = [&] {
    if (!started.load()) {
      log->warn("SIGHUP while configuring: ignored (a reload needs a running deployment)");
      return;
    }
    log->info("SIGHUP: reading {} and its cfg files again", deploymentFile);
    std::vector<std::string> needRestart;
    if (star::Status s = deployment.reload(needRestart); !s)
      log->error("reload refused, the deployment runs on unchanged: {}", s.message());
    else
      log->info("reload done");
    for (const std::string& what : needRestart)
      log->warn("changed, but read at start only (restart to apply): {}", what);
  };
  // Out of threads or address space before anything started: said, not an abort.
  std::optional<SignalWatcher> watcher;
  try {
    watcher.emplace(runtime, onHangup);
  } catch (const std::system_error& e) {
    std::cerr << "star-deploy: cannot start the thread that watches signals: " << e.what()
              << "\nstar-deploy: nothing was started\n";
    return 2;
  }
  const auto bound = std::chrono::milliseconds(static_cast<int64_t>(stopBound * 1000));
  // The result line is the last thing on stdout; logs go to stderr.
  auto printResult = [&](const star::DeploymentOutcome& outcome, const star::Status& stopped) {
    std::cout << deployment.resultLine(outcome, stopped) << std::endl;
  };
  const star::Status loaded = deployment.load(spec.value(), overrides);
  if (const auto interrupted = runtime.outcome()) {
    log->info("stopped on {} while configuring: nothing was started", interrupted->message);
    printResult({interrupted->kind, false, interrupted->who,
                 interrupted->message + " while configuring: nothing was started"},
                star::Status::Ok());
    return 130;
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
    printResult({star::DeploymentOutcome::Kind::Failed, false, "star-deploy",
                 "start failed: " + s.message()},
                star::Status::Ok());
    return 1;
  }
  const star::DeploymentOutcome outcome = runtime.waitForOutcome();
  const star::Status stopped = deployment.stop(bound);
  if (!stopped) {
    log->error("stop did not complete: {}", stopped.message());
    printResult(outcome, stopped);
    std::fflush(nullptr);
    // A hung thread still references the components: leave without destroying them.
    std::_Exit(3);
  }
  using Kind = star::DeploymentOutcome::Kind;
  int code = 1;
  switch (outcome.kind) {
    case Kind::Done:
      log->info("{} reports the deployment done ({})", outcome.who,
                outcome.success ? "success" : "failure");
      code = outcome.success ? 0 : 1;
      break;
    case Kind::Failed:
      log->error("{} failed: {}", outcome.who, outcome.message);
      break;
    case Kind::Timeout:
      log->error("{} timed out: {}", outcome.who, outcome.message);
      break;
    case Kind::StopRequested:
      log->info("stopped on {}", outcome.message);
      code = 130;
      break;
  }
  printResult(outcome, stopped);
  return code;
}
