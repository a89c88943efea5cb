#pragma once
// Loads a kinematics plugin as a deployment would: from STAR_PLUGIN_PATH, with the properties
// of its shipped cfg file and optional overrides.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <memory>

#include "Prob3Reference.hpp"
#include "star/ArmKinematicsInterface.hpp"
#include "star/Config.hpp"
#include "star/PluginSetup.hpp"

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

inline star::Transform3D toTransform(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  return star::Transform3D(
      {t.translation().x(), t.translation().y(), t.translation().z()},
      {r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)});
}

inline Eigen::Isometry3d toIsometry(const star::Transform3D& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    out.translation()[i] = t.position()[static_cast<size_t>(i)];
    for (int j = 0; j < 3; ++j) out.linear()(i, j) = t.r(i, j);
  }
  return out;
}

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
