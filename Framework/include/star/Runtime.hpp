#pragma once
// What components of one process share: the clock, the plugin loader, the transports, and the
// channel through which they tell the runner that the deployment is done or has failed.
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "star/Clock.hpp"
#include "star/Config.hpp"
#include "star/Plugin.hpp"
#include "star/Topic.hpp"

namespace star {

// How a deployment ended. The runner turns it, with what the components add
// (StarComponent::addResultFields), into the one result line (Deployment::result).
struct DeploymentOutcome {
  enum class Kind {
    Done,           // a component said the deployment is done (success or not)
    Failed,         // an activity failed (Error)
    StopRequested,  // the runner was asked to stop (SIGINT, SIGTERM)
    Timeout,        // a component gave up waiting (e.g. for an answer that never came)
  };
  Kind kind = Kind::StopRequested;
  bool success = false;
  std::string who;      // component or activity path
  std::string message;  // the reason, in words
};
// "done", "failed", "interrupted" or "timeout": the `result` of the result line.
const char* resultName(const DeploymentOutcome& o);

class Runtime {
 public:
  explicit Runtime(Clock& clock,
                   PluginLoader loader = PluginLoader(PluginLoader::searchPathFromEnvironment()));
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  Clock& clock() { return clock_; }
  PluginLoader& plugins() { return loader_; }
  InProcessTransport& inProcess() { return inProcess_; }
  // The transport of that name: inprocess, one added, or the plugin star_transport_<name>
  // (loaded and configured on first use), or why there is none.
  Expected<Transport*> transport(const std::string& name);
  // What a deployment gives its transports: its name (TransportContext::node) and their
  // properties. Each one named is loaded and configured now, so that a bad value fails before
  // any component is configured; the first error names the entry's file and line.
  Status configureTransports(std::string deployment, std::vector<TransportEntry> entries);

  // Called from any thread. The first outcome wins; later ones are logged only.
  void reportDone(const std::string& who, bool success, std::string result);
  void reportError(const std::string& who, std::string reason);
  void reportTimeout(const std::string& who, std::string reason);
  void requestStop(std::string why);

  // Blocks the calling thread (not an activity) until an outcome is reported.
  DeploymentOutcome waitForOutcome();
  std::optional<DeploymentOutcome> outcome() const;

 private:
  void report(DeploymentOutcome o);

  Clock& clock_;
  PluginLoader loader_;
  InProcessTransport inProcess_;
  std::mutex transportsMutex_;
  std::vector<std::shared_ptr<Transport>> transports_;
  std::string deployment_;                    // under transportsMutex_
  std::vector<TransportEntry> transportCfg_;  // under transportsMutex_
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<DeploymentOutcome> outcome_;
  Logger logger_ = makeLogger("runtime");
};

}  // namespace star
