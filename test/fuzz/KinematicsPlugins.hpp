#pragma once
// The two kinematics plugins, loaded as a deployment loads them (from the build's lib folder,
// with their shipped cfg files), for the fuzz targets.
#include <memory>
#include <string>

#include "star/ArmKinematicsInterface.hpp"
#include "star/Config.hpp"
#include "star/PluginSetup.hpp"

namespace starfuzz {

inline const char* const kKinematicsPlugins[2] = {"arm_prob3_kinematics",
                                                  "arm_prob3_analytic_kinematics"};

// The plugin made as a deployment makes it (its shipped cfg), with `urdf` for its Urdf
// property, and set up. The shipped URDF by its full path: a fuzzer does not run with
// env-star.sh sourced.
inline star::Expected<std::shared_ptr<star::ArmKinematicsInterface>> startKinematics(
    const std::string& plugin, const std::string& urdf = STAR_SOURCE_DIR "/urdf/prob3.urdf") {
  static star::PluginLoader loader({STAR_FUZZ_PLUGIN_DIR});
  static star::RealtimeClock clock;
  const star::PluginSettings settings{STAR_SOURCE_DIR "/cfg/plugins/" + plugin + ".xml",
                                      {{"Urdf", urdf, star::Source{"fuzz target", 0}}}};
  return star::startPlugin<star::ArmKinematicsInterface>(loader, plugin, settings,
                                                         {&clock, nullptr, plugin});
}

// The plugin with the shipped URDF, or nullptr.
inline std::shared_ptr<star::ArmKinematicsInterface> makeKinematics(const std::string& plugin) {
  auto k = startKinematics(plugin);
  return k ? k.value() : nullptr;
}

}  // namespace starfuzz
