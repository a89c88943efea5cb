#pragma once
// The three functionalities a JOINT motion around obstacles is planned with (the KDL kinematics,
// the FCL collision model on a scene, the OMPL planner), each loaded as a deployment would, and an
// independent judge of the result: the collision reference of test/collision (the P-Rob 3's shapes
// from docs/prob3.md placed by the reference FK, no FCL, no URDF, no plugin) with the scene's
// boxes added, sampled on the robot's unpadded surfaces.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "CollisionReference.hpp"
#include "star/ArmKinematicsInterface.hpp"
#include "star/CollisionInterface.hpp"
#include "star/Config.hpp"
#include "star/MotionPlanningInterface.hpp"
#include "star/PluginSetup.hpp"
#include "star/trajectory/Sampling.hpp"

namespace planningtest {

struct Box {
  std::string name;
  Eigen::Vector3d size, centre;  // axis-aligned, in the base frame
};

// A scene file: the table and the boxes.
inline std::string writeScene(const std::string& name, const std::vector<Box>& boxes) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream f(path);
  f << "<?xml version=\"1.0\"?>\n<scene>\n  <halfspace name=\"table\" normal=\"0 0 1\"/>\n";
  for (const Box& b : boxes)
    f << "  <box name=\"" << b.name << "\" size=\"" << b.size.x() << " " << b.size.y() << " "
      << b.size.z() << "\" xyz=\"" << b.centre.x() << " " << b.centre.y() << " " << b.centre.z()
      << "\"/>\n";
  f << "</scene>\n";
  return path;
}

template <class I>
std::shared_ptr<I> load(const std::string& plugin,
                        const std::map<std::string, std::string>& overrides = {}) {
  static star::RealtimeClock clock;  // outlives every plugin made here
  star::PluginLoader loader({STAR_BUILD_LIB_DIR});
  star::PluginSettings settings{STAR_SOURCE_DIR "/cfg/plugins/" + plugin + ".xml", {}};
  for (const auto& [key, value] : overrides)
    settings.properties.push_back({key, value, star::Source{"test override", 0}});
  auto made = star::startPlugin<I>(loader, plugin, settings, {&clock, nullptr, plugin});
  EXPECT_TRUE(made.ok()) << plugin << ": " << made.message();
  return made ? made.value() : nullptr;
}

struct Functionalities {
  std::shared_ptr<star::ArmKinematicsInterface> k;
  std::shared_ptr<star::CollisionInterface> c;
  std::shared_ptr<star::MotionPlanningInterface> planner;
  bool ok() const { return k && c && planner; }
};

inline Functionalities loadAll(const std::string& scene,
                               const std::map<std::string, std::string>& planner = {}) {
  return {load<star::ArmKinematicsInterface>("arm_prob3_kinematics"),
          load<star::CollisionInterface>("fcl_collision", {{"Scene", scene}}),
          load<star::MotionPlanningInterface>("ompl_planning", planner)};
}

// The reference's verdict on one configuration: "" when no sample of an unpadded robot surface
// lies inside a box, under the table or inside a link it is checked against; else what touches.
inline std::string referenceCollision(const std::vector<double>& q, const std::vector<Box>& boxes) {
  prob3ref::Q r;
  for (size_t j = 0; j < 6; ++j) r[j] = q[j];
  // 5 mm against the boxes; the arm against itself and the table (the plugin pads by 10 mm, so a
  // coarser 2 cm is enough there, and the pairwise test is the costly one).
  constexpr double kSpacing = 0.005, kSelfSpacing = 0.02;
  const collref::Verdict self = collref::judge(r, 0.0, kSelfSpacing);
  if (self.certainCollision) return self.pair;
  for (const collref::Placed& p : collref::place(r, 0.0)) {
    if (p.shape.link == 0) continue;  // the base stands on the table, beside the boxes
    for (const Eigen::Vector3d& x : collref::samples(p, kSpacing))
      for (const Box& b : boxes) {
        collref::Placed box{{0, 'b', false, b.centre, b.size}, Eigen::Isometry3d::Identity()};
        box.at.translation() = b.centre;
        if (collref::pointDistance(box, x) < 0)
          return std::string(collref::linkName(p.shape.link)) + "/" + b.name;
      }
  }
  return "";
}

// Every `dt` of the trajectory as the driver samples it, judged by the reference: the first
// sample that collides, or "".
inline std::string firstReferenceCollision(const star::manipulation_msgs::JointTrajectory& t,
                                           const std::vector<Box>& boxes, double dt = 0.01) {
  star::trajectory::TrajectorySampler sampler;
  std::vector<double> q, qd, qdd;
  const double end = t.duration();
  for (size_t i = 0;; ++i) {
    const double at = std::min(end, static_cast<double>(i) * dt);
    sampler.sample(t, at, q, qd, qdd);
    if (std::string hit = referenceCollision(q, boxes); !hit.empty()) {
      std::ostringstream os;
      os << hit << " at t = " << at << " s";
      return os.str();
    }
    if (at >= end) return "";
  }
}

}  // namespace planningtest
