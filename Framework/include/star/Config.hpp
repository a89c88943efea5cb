#pragma once
// The cfg file of one component, parsed with line numbers so that every later error can say
// where the offending value came from.
//
//   <component name="ArmDriver">
//     <properties> <property name="Key">value</property> </properties>
//     <activity name="JointControlActivity">
//       <properties> ... </properties>
//       <publishers> <publisher name="joint_state" topic="joint_state"/> </publishers>
//       <subscribers>
//         <subscriber name="joint_trajectory" topic="joint_trajectory" semantics="queue(4)"/>
//       </subscribers>
//     (a port may also name its transport="..."; a subscriber its initial="none|last")
//       <functionalities>
//         <functionality name="ArmInterface" plugin="arm_simulated"> <property .../>
//         </functionality>
//       </functionalities>
//     </activity>
//   </component>
#include <string>
#include <vector>

#include "star/Status.hpp"

namespace star {

struct Source {
  std::string file;  // or "--set"
  int line = 0;
  std::string text() const { return line > 0 ? file + ":" + std::to_string(line) : file; }
};

struct PropertyEntry {
  std::string name, value;
  Source source;
};

struct PortEntry {
  std::string name, topic, transport, semantics, initial;  // empty: keep the code's default
  Source source;
};

// A transport's properties in a deployment (star/Deployment.hpp):
//   <transport name="dds"> <property name="DomainId">7</property> </transport>
struct TransportEntry {
  std::string name;
  Source source;
  std::vector<PropertyEntry> properties;
};

struct FunctionalityEntry {
  std::string name, plugin;  // plugin empty: the code's default
  Source source;
  std::vector<PropertyEntry> properties;
};

struct ActivityEntry {
  std::string name;
  Source source;
  std::vector<PropertyEntry> properties;
  std::vector<PortEntry> publishers, subscribers;
  std::vector<FunctionalityEntry> functionalities;
};

struct ComponentConfig {
  std::string name;
  Source source;
  std::vector<PropertyEntry> properties;
  std::vector<ActivityEntry> activities;
  std::vector<FunctionalityEntry> functionalities;  // component-level (rare; same form)
  bool empty() const { return properties.empty() && activities.empty() && functionalities.empty(); }
};

// A plugin's own cfg file (the properties a `cfg` attribute on <functionality> refers to):
//   <functionality plugin="arm_prob3_kinematics"> <property name="Key">value</property> ...
struct FunctionalityConfig {
  std::string plugin;
  std::vector<PropertyEntry> properties;
};
Expected<FunctionalityConfig> parseFunctionalityConfig(const std::string& path);

// Applies cfg entries to `set`; the first error names the entry's file and line, the key,
// `owner` (e.g. "activity 'C.A'"), the type and unit, and what is wrong.
class PropertySet;
Status applyProperties(PropertySet& set, const std::vector<PropertyEntry>& entries,
                       const std::string& owner);

// Parses a component cfg; errors name the file, the line and the element or key.
Expected<ComponentConfig> parseComponentConfig(const std::string& path);
Expected<ComponentConfig> parseComponentConfigText(const std::string& xml,
                                                   const std::string& nameForErrors);

// Sets `entry` in `list`: replaces the entry of the same name, or appends it.
void upsertProperty(std::vector<PropertyEntry>& list, PropertyEntry entry);

// Lays `layer` over `base`, by name: a property replaces the value; a port replaces the
// attributes the layer gives (topic, transport, semantics, initial); a functionality that names a
// plugin replaces the whole entry, one that only gives properties adds them to the entry's;
// activities merge their properties, ports and functionalities. What is new is added, and
// configure() checks it as it checks the file.
void mergeConfig(ComponentConfig& base, const ComponentConfig& layer);

// "Component.Property=value", "Component.Activity.Property=value" or
// "Component.Functionality.Property=value".
struct Override {
  std::string component;
  std::vector<std::string> path;  // after the component
  std::string value;
  std::string text;  // as given, for messages
};
Expected<Override> parseOverride(const std::string& text);

// Where a file names other files: its own folder and that folder's parent (a deployment in
// cfg/deployments names files in cfg/). For findConfigFile's extraDirs.
std::vector<std::string> foldersAround(const std::string& file);

// Finds a cfg-relative file: as given if absolute or present from the working directory, else
// in each STAR_CFG_PATH directory, then in `extraDirs`. Not found: the error names every path
// tried, the working directory's first.
Expected<std::string> findConfigFile(const std::string& name,
                                     const std::vector<std::string>& extraDirs = {});

}  // namespace star
