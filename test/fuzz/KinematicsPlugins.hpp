#pragma once
// The two kinematics plugins, loaded as a deployment loads them (from the build's lib folder,
// with their shipped cfg files), for the fuzz targets.
#include <memory>
#include <string>

#include "star/ArmKinematicsInterface.hpp"
#include "star/Config.hpp"
#include "star/Plugin.hpp"

namespace starfuzz {

inline const char* const kKinematicsPlugins[2] = {"arm_prob3_kinematics",
                                                  "arm_prob3_analytic_kinematics"};

// The plugin made and its properties applied, not started (so that a target may change them).
inline std::shared_ptr<star::ArmKinematicsInterface> makeKinematics(const std::string& plugin) {
  static star::PluginLoader loader({STAR_FUZZ_PLUGIN_DIR});
  auto made = loader.create<star::ArmKinematicsInterface>(plugin);
  if (!made) return nullptr;
  auto cfg = star::parseFunctionalityConfig(STAR_SOURCE_DIR "/cfg/plugins/" + plugin + ".xml");
  if (!cfg || !star::applyProperties(made.value()->properties(), cfg->properties, plugin))
    return nullptr;
  // The shipped URDF by its full path: a fuzzer does not run with env-star.sh sourced.
  star::PropertyBase* urdf = made.value()->properties().find("Urdf");
  if (!urdf || !urdf->setFromText(STAR_SOURCE_DIR "/urdf/prob3.urdf")) return nullptr;
  return made.value();
}

inline star::FunctionalityContext fuzzContext(const std::string& plugin) {
  static star::RealtimeClock clock;
  return {&clock, nullptr, plugin};
}

}  // namespace starfuzz
