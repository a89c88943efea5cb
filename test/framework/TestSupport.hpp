#pragma once
// Helpers shared by the framework tests.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "star/Component.hpp"

namespace startest {

inline star::ComponentConfig cfgFromText(const std::string& xml,
                                         const std::string& file = "test.xml") {
  auto cfg = star::parseComponentConfigText(xml, file);
  EXPECT_TRUE(cfg.ok()) << cfg.message();
  return cfg.ok() ? cfg.value() : star::ComponentConfig{};
}

inline star::PluginLoader testLoader() {
  return star::PluginLoader({STAR_TEST_PLUGIN_DIR, STAR_BUILD_LIB_DIR});
}

// Takes a component back to Created from any state: stopped, recovered from Error, cleaned up.
inline void tearDown(star::StarComponent& c) {
  c.stop();
  if (c.state() == star::State::Error) c.recover();
  c.cleanup();
}

// Stops a component when the test leaves, whatever happens.
struct StopOnExit {
  star::StarComponent& c;
  ~StopOnExit() { tearDown(c); }
};

}  // namespace startest
