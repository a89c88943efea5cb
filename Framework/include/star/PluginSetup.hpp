#pragma once
// Making a plugin ready the way a component's configure makes each functionality: load it,
// give it its properties (those of its cfg file, then the caller's own), check that every
// required one is set, and run its setup(). Components get this from their cfg; a tool or a
// test that uses a plugin on its own calls startPlugin.
#include <memory>
#include <string>
#include <vector>

#include "star/Config.hpp"
#include "star/Functionality.hpp"
#include "star/Plugin.hpp"

namespace star {

// For an object already made (a component holds it type-erased): applies `properties` in
// order (a later entry of the same name wins), checks the required ones and runs setup(); an
// exception from setup() is a failure. Errors name the entry's file, line and key and `owner`
// ("plugin arm_simulated"); a missing required property is placed at `namedAt`, where the
// plugin was chosen (nothing placed when empty).
Status setUpPlugin(Functionality& f, const std::vector<PropertyEntry>& properties,
                   FunctionalityContext context, const std::string& owner,
                   const Source& namedAt = {});

// Loads plugin `plugin` (library lib<plugin>.so on the loader's path) as interface I and sets
// it up as above. The properties usually start with those of its cfg file:
//   auto cfg = parseFunctionalityConfig(path);
//   auto k = startPlugin<ArmKinematicsInterface>(loader, "arm_prob3_kinematics",
//                                                cfg->properties, {&clock, logger, "kinematics"});
// The object keeps its library loaded; call its dismiss() when done with it.
template <class I>
Expected<std::shared_ptr<I>> startPlugin(PluginLoader& loader, const std::string& plugin,
                                         const std::vector<PropertyEntry>& properties,
                                         FunctionalityContext context) {
  auto made = loader.create<I>(plugin);
  if (!made) return made.status();
  if (Status s = setUpPlugin(*made.value(), properties, std::move(context), "plugin " + plugin); !s)
    return s;
  return made.value();
}

}  // namespace star
