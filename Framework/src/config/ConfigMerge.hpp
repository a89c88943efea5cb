#pragma once
// The one home of merging cfg entries (ConfigMerge.cpp holds also the public mergeConfig,
// upsertProperty and parseOverride of star/Config.hpp): what the parser, the engine and a
// reload need to lay one cfg over another and to read what a slot ends up with.
#include <string>
#include <vector>

#include "star/Activity.hpp"
#include "star/Config.hpp"

namespace star::detail {

VariantActivity* findActivity(const std::vector<VariantActivity*>& activities,
                              const std::string& name);
const ActivityEntry* findActivityEntry(const ComponentConfig& cfg, const std::string& activity);

// `layer`'s properties over `base`'s, by name.
void mergeProperties(std::vector<PropertyEntry>& base, const std::vector<PropertyEntry>& layer);
// The properties a list ends up setting, by name (later entries win), sorted.
std::vector<PropertyEntry> mergedByName(const std::vector<PropertyEntry>& entries);

// The --set overrides of `component` laid over `cfg` as entries of their own (their source
// is "--set TEXT"), so that they pass exactly the checks of a file's entries.
// Component.Name.Property goes to activity Name if there is one, else to the component-level
// entry of functionality Name (which reaches that slot in every activity); anything else is an
// error naming what the component has.
Expected<ComponentConfig> withOverrides(const ComponentConfig& cfg,
                                        const std::vector<Override>& overrides,
                                        const std::string& component,
                                        const std::vector<VariantActivity*>& activities);

// What the cfg says for one activity's slot: the plugin, where that was said, and the entries
// whose properties apply, in order: the activity's own first, then component-level ones, which
// hold the --set overrides and so must come last. The plugin is the last one named, else the
// code's default.
struct SlotConfig {
  std::string plugin;
  Source pluginSource;
  std::vector<const FunctionalityEntry*> entries;
};
SlotConfig slotConfig(const ComponentConfig& cfg, const VariantActivity& activity,
                      const FunctionalitySlot& slot);

// The properties a list of entries ends up setting, by name (later entries win), sorted.
std::vector<PropertyEntry> mergedProperties(const std::vector<const FunctionalityEntry*>& entries);

}  // namespace star::detail
