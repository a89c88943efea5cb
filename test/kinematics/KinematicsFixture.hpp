#pragma once
// Loads a kinematics plugin as a deployment would: from STAR_PLUGIN_PATH, with the properties
// of its shipped cfg file and optional overrides.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "Prob3Reference.hpp"
#include "star/ArmKinematicsInterface.hpp"
#include "star/Config.hpp"
#include "star/PluginSetup.hpp"
#include "star/eigen/EigenFrames.hpp"

namespace startest {

struct LoadedKinematics {
  std::shared_ptr<star::ArmKinematicsInterface> k;
  star::Status status = star::Status::Ok();
};

inline LoadedKinematics loadKinematics(const std::string& plugin,
                                       const std::map<std::string, std::string>& overrides = {}) {
  static star::RealtimeClock clock;  // outlives every plugin made here
  LoadedKinematics out;
  star::PluginLoader loader({STAR_BUILD_LIB_DIR});
  star::PluginSettings settings{STAR_SOURCE_DIR "/cfg/plugins/" + plugin + ".xml", {}};
  for (const auto& [key, value] : overrides)
    settings.properties.push_back({key, value, star::Source{"test override", 0}});
  auto made = star::startPlugin<star::ArmKinematicsInterface>(loader, plugin, settings,
                                                              {&clock, nullptr, plugin});
  if (made) out.k = made.value();
  out.status = made.status();
  return out;
}

inline constexpr const char* kKdlPlugin = "arm_prob3_kinematics";
inline constexpr const char* kAnalyticPlugin = "arm_prob3_analytic_kinematics";

// The opening of the plugin tests: the KDL plugin loaded as a deployment would, in k; a test of
// another plugin loads it beside with load().
class KinematicsPluginTest : public ::testing::Test {
 protected:
  void SetUp() override { k = load(kKdlPlugin); }
  // With its shipped cfg; a plugin that does not load fails the test before its body runs.
  star::ArmKinematicsInterface* load(const char* plugin) {
    loaded_.push_back(loadKinematics(plugin));
    const LoadedKinematics& l = loaded_.back();
    [&] { ASSERT_TRUE(l.status.ok()) << plugin << ": " << l.status.message(); }();
    return l.k.get();
  }
  star::ArmKinematicsInterface* k = nullptr;

 private:
  std::vector<LoadedKinematics> loaded_;
};

// For a test that holds for every kinematics plugin: TEST_P on this, the plugin's library name
// as the parameter.
class EachKinematicsPlugin : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    loaded_ = loadKinematics(GetParam());
    ASSERT_TRUE(loaded_.status.ok()) << GetParam() << ": " << loaded_.status.message();
    k = loaded_.k.get();
  }
  star::ArmKinematicsInterface* k = nullptr;

 private:
  LoadedKinematics loaded_;
};

#define STAR_FOR_EACH_KINEMATICS_PLUGIN(Suite)                                                \
  INSTANTIATE_TEST_SUITE_P(                                                                   \
      Plugins, Suite, ::testing::Values(::startest::kKdlPlugin, ::startest::kAnalyticPlugin), \
      [](const ::testing::TestParamInfo<const char*>& info) {                                 \
        return std::string(info.param) == ::startest::kKdlPlugin ? std::string("Kdl")         \
                                                                 : std::string("ClosedForm"); \
      })

inline std::vector<double> vec(const prob3ref::Q& q) { return {q.begin(), q.end()}; }
inline prob3ref::Q arr(const std::vector<double>& v) {
  prob3ref::Q q{};
  std::copy(v.begin(), v.end(), q.begin());
  return q;
}

inline double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

}  // namespace startest
