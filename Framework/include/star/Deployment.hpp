#pragma once
// A deployment: which components run in this process, from which library, with which cfg.
//
//   <deployment name="prob3_sim">
//     <transport name="dds"> <property name="DomainId">7</property> </transport>
//     <component name="ArmDriver" library="arm_driver" cfg="ArmDriver.xml"/>
//   </deployment>
//
// A <transport> gives the properties of a transport its ports name (optional; each one loaded
// and configured before any component, so that a bad value starts nothing).
//
// A <component> may hold what a cfg file holds (properties, functionalities, activities); it is
// laid over the cfg (mergeConfig), so that a deployment says how it differs from the shipped
// cfg, e.g. another plugin or a port on another transport, instead of copying the file.
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "star/Component.hpp"
#include "star/Config.hpp"
#include "star/Runtime.hpp"

namespace star {

struct DeploymentSpec {
  struct Entry {
    std::string name, library, cfg;
    Source source;
    ComponentConfig layer;  // from the deployment file; empty if it gives nothing
  };
  std::string name, file;
  std::vector<TransportEntry> transports;
  std::vector<Entry> components;
};

Expected<DeploymentSpec> parseDeployment(const std::string& path);

// The cfg of one deployed component: its file (found next to the deployment, in its parent
// folder, or on STAR_CFG_PATH) with the deployment's layer over it.
Expected<ComponentConfig> componentConfig(const DeploymentSpec& spec,
                                          const DeploymentSpec::Entry& entry);

class Deployment {
 public:
  explicit Deployment(Runtime& runtime);
  ~Deployment();
  Deployment(const Deployment&) = delete;
  Deployment& operator=(const Deployment&) = delete;

  // Loads and configures every component; on any error none stays configured.
  Status load(const DeploymentSpec& spec, const std::vector<Override>& overrides);
  // Starts the components in file order; on failure stops those already started.
  Status start();
  Status stop(std::chrono::milliseconds bound = std::chrono::milliseconds(3000));
  // Reads the deployment and cfg files again and hands each component its new cfg
  // (StarComponent::reconfigure: changed functionalities are swapped at run time; what needs a
  // restart is named in `needRestart`). The components themselves must not have changed.
  Status reload(std::vector<std::string>& needRestart);
  // The run's one result line (a JSON object, no newline): `result` (done, failed, interrupted,
  // timeout), `reason`, then the fields every component adds (addResultFields), in deployment
  // order. Call it after stop(); `stopped` is what stop() returned: a thread that hung makes the
  // result "timeout" and its component adds nothing.
  std::string resultLine(const DeploymentOutcome& outcome, const Status& stopped = Status::Ok());
  StarComponent* find(const std::string& name) const;
  const std::vector<std::shared_ptr<StarComponent>>& components() const { return components_; }

 private:
  Runtime& runtime_;
  std::mutex mutex_;  // reload() runs in the signal thread; load/stop in the main one
  DeploymentSpec spec_;
  std::vector<Override> overrides_;
  std::vector<std::shared_ptr<StarComponent>> components_;
  Logger logger_ = makeLogger("deployment");
};

}  // namespace star
