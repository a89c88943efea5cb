#pragma once
// Making a plugin ready the way a component's configure makes each functionality: load it,
// give it its properties (those of its cfg file, then the caller's own), check that every
// required one is set, and run its configureHook(). Components get this from their cfg; a tool or a
// test that uses a plugin on its own calls startPlugin.
#include <memory>
#include <string>
#include <vector>

#include "star/Config.hpp"
#include "star/Functionality.hpp"
#include "star/Plugin.hpp"

namespace star {

// Where a plugin's properties come from, in this order.
struct PluginSettings {
  // Its cfg file (<functionality plugin="..."> with <property> children). Empty: the shipped
  // plugins/<plugin>.xml, found as cfg files are (findConfigFile), if there is one.
  std::string cfgFile;
  // Applied after the file's; a later entry of the same name wins.
  std::vector<PropertyEntry> properties;
};

namespace detail {
// The steps after loading, for an object already made (a component holds its objects
// type-erased): applies `properties` in order, checks the required ones, runs configureHook() (an
// exception is a failure). Errors name the entry's file, line and key and `owner`; a missing
// required property is placed at `namedAt`, where the plugin was chosen (nowhere when empty).
Status setUp(Functionality& f, const std::vector<PropertyEntry>& properties,
             FunctionalityContext context, const std::string& owner, const Source& namedAt);
// startPlugin's steps after loading: reads the cfg file, then setUp.
Status setUpPlugin(Functionality& f, const std::string& plugin, const PluginSettings& settings,
                   FunctionalityContext context);
}  // namespace detail

// Loads plugin `plugin` (lib<plugin>.so on the loader's path) as interface I, gives it its
// properties and sets it up:
//   auto k = star::startPlugin<star::ArmKinematicsInterface>(
//       loader, "arm_prob3_kinematics", {}, {&clock, star::makeLogger("kinematics"),
//       "kinematics"});
// Errors say which file, line and key, or "plugin NAME: setup failed: why". The object keeps
// its library loaded; call its cleanupHook() when done with it.
template <class I>
Expected<std::shared_ptr<I>> startPlugin(PluginLoader& loader, const std::string& plugin,
                                         const PluginSettings& settings,
                                         FunctionalityContext context) {
  auto made = loader.create<I>(plugin);
  if (!made) return made.status();
  if (Status s = detail::setUpPlugin(*made.value(), plugin, settings, std::move(context)); !s)
    return s;
  return made.value();
}

}  // namespace star
