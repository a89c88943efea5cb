#pragma once
// The fcl_collision plugin loaded as a deployment would: its shipped cfg, then overrides.
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "star/CollisionInterface.hpp"
#include "star/Config.hpp"
#include "star/Plugin.hpp"

namespace startest {

struct LoadedCollision {
  std::shared_ptr<star::CollisionInterface> c;
  star::Status status = star::Status::Ok();
};

inline LoadedCollision loadCollision(const std::map<std::string, std::string>& overrides = {}) {
  static star::RealtimeClock clock;  // outlives every plugin made here
  LoadedCollision out;
  star::PluginLoader loader({STAR_BUILD_LIB_DIR});
  auto made = loader.create<star::CollisionInterface>("fcl_collision");
  if (!made) {
    out.status = made.status();
    return out;
  }
  out.c = made.value();
  auto cfg = star::parseFunctionalityConfig(STAR_SOURCE_DIR "/cfg/plugins/fcl_collision.xml");
  if (!cfg) {
    out.status = cfg.status();
    return out;
  }
  out.status = star::applyProperties(out.c->properties(), cfg->properties, "fcl_collision");
  for (const auto& [key, value] : overrides) {
    if (!out.status) return out;
    star::PropertyBase* p = out.c->properties().find(key);
    out.status = p ? p->setFromText(value) : star::Status::Failure("no property " + key);
  }
  if (out.status) out.status = out.c->configure({&clock, nullptr, "fcl_collision"});
  return out;
}

inline std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace startest
