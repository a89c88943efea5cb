#pragma once
// A component: a named set of activities with one cfg file. It is configured from its cfg
// (plus --set overrides), started, stopped, and recovered from Error.
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "star/Activity.hpp"
#include "star/Config.hpp"
#include "star/Plugin.hpp"
#include "star/Property.hpp"
#include "star/Runtime.hpp"

namespace star {

namespace detail {
class Configurator;
}

class StarComponent {
 public:
  static constexpr const char* kInterfaceName = "star::StarComponent";

  StarComponent();
  virtual ~StarComponent();
  StarComponent(const StarComponent&) = delete;
  StarComponent& operator=(const StarComponent&) = delete;

  const std::string& name() const { return name_; }
  void setName(std::string name) { name_ = std::move(name); }
  State state() const { return state_.load(); }
  // Ok, or the first activity failure that put the component in Error.
  Status error() const;
  PropertySet& properties() { return properties_; }
  const std::vector<VariantActivity*>& activities() const { return activities_; }
  VariantActivity* findActivity(const std::string& name) const;

  // The lifecycle. Each step is allowed from the states named, and refused otherwise with the
  // reason (nothing changes):
  //   configure  Created             -> Configured
  //   start      Configured, Stopped -> Running
  //   stop       Running             -> Stopped (from Error: joins what still runs, stays Error)
  //   recover    Error               -> Configured
  //   cleanup    Configured, Stopped -> Created (from Created: nothing to do)
  // An activity whose hook fails puts the component in Error.

  // Applies the cfg and the overrides, loads the functionalities, connects the ports and runs
  // every activity's configureHook(). On failure nothing stays connected or loaded, the state stays
  // Created and the reason names the file, line and key.
  Status configure(const ComponentConfig& cfg, const std::vector<Override>& overrides,
                   Runtime& runtime);
  Status start();
  // Stops every activity and waits up to `bound` for each; a hang is reported in the result.
  Status stop(std::chrono::milliseconds bound = std::chrono::milliseconds(3000));
  // From Error: stops what still runs and returns to Configured.
  Status recover();
  // Releases functionalities and disconnects ports; back to Created. Refused while a thread
  // runs (Running: stop first; Error: recover first).
  Status cleanup();

  // Run-time plugin swap: every activity's functionality `entry.name` gets a new object of
  // `entry.plugin` (empty: the current plugin) with `entry.properties`. All are made and set up
  // in the calling thread first, so a failure changes nothing; then each activity installs its
  // own between two updateHook() calls (an activity that is not running, at once) and dismisses the
  // old one. Configured, Running or Stopped components only.
  // `activity` non-empty: only that activity's slot.
  Status swapFunctionality(const FunctionalityEntry& entry, const std::string& activity = "");

  // A running component takes a changed cfg (with the same overrides as at configure): every
  // functionality whose plugin or properties changed is swapped as above. Other changes
  // (component or activity properties, ports) are read at configure time only: each is named
  // in `needRestart` and not applied.
  Status reconfigure(const ComponentConfig& cfg, const std::vector<Override>& overrides,
                     std::vector<std::string>& needRestart);

  // Ends the deployment: tells the runner that it has finished, successfully or not, and why
  // (in words; the fields of the result line come from addResultFields). Any thread may call
  // it, typically an activity through component(); the first outcome reported wins.
  void deploymentDone(bool success, std::string reason);
  // Ends the deployment because this component gave up waiting: the result is "timeout".
  void deploymentTimeout(std::string reason);

  // What this component adds to the deployment's result line (a JSON object), however the run
  // ended: done, failed, interrupted or timed out. The runner calls it once, after every
  // activity's thread has ended (so it may read what they left without locks), and never for
  // a component whose thread hung. Fields of later components replace equal names.
  virtual void addResultFields(nlohmann::json& /*fields*/) {}
  // Some activity's thread has not finished.
  bool threadsActive() const;

 protected:
  template <class... T>
  void registerProperty(VProperty<T>&... p) {  // one or more
    (properties_.add(p), ...);
  }
  // After every activity was configured: checks that span activities.
  virtual Status configureHook() { return Status::Ok(); }
  // Whether functionality `name` may be swapped while the component runs (swapFunctionality
  // refuses it otherwise, and reconfigure reports it as needing a restart). A component says no
  // for a functionality it prepares in an activity's startHook(), such as a connection.
  virtual bool swappableAtRunTime(const std::string& /*name*/) const { return true; }
  const Logger& logger() const { return logger_; }

 private:
  friend class VariantActivity;  // registers itself, reports its failure
  friend class Deployment;       // starts several components at once

  // The two halves of start(): a deployment prepares every component (subscribers accept
  // samples from then on) before it launches any thread.
  Status prepareStart();
  Status launch();
  void addActivity(VariantActivity& activity) { activities_.push_back(&activity); }
  // Called by an activity whose hook failed.
  void activityFailed(VariantActivity& activity, const std::string& reason);
  // Undoes configure: activities back to Created, ports disconnected, functionalities dropped.
  void release();

  std::string name_;
  Logger logger_ = makeLogger("component");
  Runtime* runtime_ = nullptr;
  PropertySet properties_;
  std::vector<VariantActivity*> activities_;
  std::unique_ptr<detail::Configurator> configurator_;
  std::atomic<State> state_{State::Created};
  mutable std::mutex mutex_;
  std::string error_;
};

}  // namespace star

// Exports a component class from its shared library.
#define STAR_EXPORT_COMPONENT(Class) STAR_EXPORT_PLUGIN(Class, ::star::StarComponent)
