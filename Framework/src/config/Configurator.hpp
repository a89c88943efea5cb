#pragma once
// The configuration engine of a component, inside the framework (this folder: the parser of
// cfg files, ConfigMerge for laying one cfg over another, ConfigFiles for finding them): it
// turns a cfg (with the --set overrides) into property values, port bindings, functionality objects
// and connected ports, undoes that, and works out what a reload changes. StarComponent keeps the
// lifecycle and calls it; the functions that compute without touching a component's state are free
// so that they can be tested without threads.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ConfigMerge.hpp"
#include "star/Activity.hpp"
#include "star/Config.hpp"

namespace star {

namespace detail {

// What the engine configures: a component's name, its own properties and its activities (which
// hold the functionality slots and the ports), and nothing else of it. References into the
// component, which is named only after it is made.
struct ConfigTarget {
  const std::string& name;
  PropertySet& properties;
  const std::vector<VariantActivity*>& activities;
};

// Every property of `set` that must be given is. `where` is the element the property belongs
// in (the component's, the activity's or the functionality's), so that the error points at
// where to add it; nothing is placed when it is empty.
Status checkRequired(const PropertySet& set, const std::string& owner, const Source& where);

// The cfg is for the component deployed as `component`.
Status checkCfgName(const ComponentConfig& cfg, const std::string& component);

// What a reload from `applied` (what configure applied) to `next` does. A functionality whose
// plugin, merged properties or input files changed is swapped, unless `swappable` says no for
// its name; everything else that changed is read at configure time only and named in
// needRestart ("C.A: ports"). `complete`: nothing waits for a restart among the
// functionalities, so the record may take the new ones (recordReload).
struct ReloadPlan {
  struct Swap {
    std::string activity;
    FunctionalityEntry entry;  // the plugin and the merged properties
  };
  std::vector<Swap> swaps;
  std::vector<std::string> needRestart;
  bool complete = true;
};
ReloadPlan planReload(const ComponentConfig& applied, const ComponentConfig& next,
                      const std::string& component, const std::vector<VariantActivity*>& activities,
                      const std::function<bool(const std::string&)>& swappable);

// What runs after a complete reload: the new functionalities, the old rest (so that a later
// reload still names what waits for a restart).
void recordReload(ComponentConfig& applied, const ComponentConfig& next);

// The engine's state for one component: what it applied and which ports it connected.
class Configurator {
 public:
  explicit Configurator(ConfigTarget target) : target_(target) {}
  Configurator(const Configurator&) = delete;
  Configurator& operator=(const Configurator&) = delete;

  // Resets every property to its default, applies the cfg and the overrides, makes and sets up
  // every functionality and connects every port. On failure nothing stays connected or made,
  // and the reason names the file, the line and the key.
  Status apply(const ComponentConfig& cfg, const std::vector<Override>& overrides,
               Runtime& runtime);
  // Disconnects the ports and drops the functionalities.
  void release();
  bool applied() const { return runtime_ != nullptr; }

  // Makes and sets up a new object for every slot `entry.name` (of `activity` only, if not
  // empty), all before any is offered, and offers them to their slots. A failure offers none.
  struct Offered {
    std::string plugin;
    size_t slots = 0;
  };
  Expected<Offered> offerSwap(const FunctionalityEntry& entry, const std::string& activity);

  // The reload: `swap` is called for each functionality to swap, in order (the first failure
  // is returned); what needs a restart is added to `needRestart`.
  Status reload(const ComponentConfig& cfg, const std::vector<Override>& overrides,
                const std::function<bool(const std::string&)>& swappable,
                const std::function<Status(const FunctionalityEntry&, const std::string&)>& swap,
                std::vector<std::string>& needRestart);

 private:
  Status applyEntries(const ComponentConfig& cfg);
  // For a component-level entry of `cfg` that names no property of the component: the paths
  // --set takes to a property of that name of an activity or of a plugin the cfg names,
  // "; did you mean Comp.Activity.P or Comp.Functionality.P?". Empty when there is none.
  std::string propertyElsewhere(const ComponentConfig& cfg) const;
  Status makeFunctionalities(const ComponentConfig& cfg);
  Status connectPorts(const ComponentConfig& cfg);
  Expected<std::shared_ptr<void>> make(FunctionalitySlot& slot, const std::string& plugin,
                                       const Source& pluginSource,
                                       const std::vector<const FunctionalityEntry*>& entries);

  ConfigTarget target_;
  Runtime* runtime_ = nullptr;
  std::vector<PortBase*> connected_;
  ComponentConfig applied_;  // overrides included, for reload
};

}  // namespace detail
}  // namespace star
