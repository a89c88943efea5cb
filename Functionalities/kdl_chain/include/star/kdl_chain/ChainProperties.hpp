#pragma once
// The properties of a kinematics plugin that reads its chain from a URDF (the shipped KDL and
// closed-form plugins, and the collision model's chain): the file, the chain's ends, and the
// acceleration limits a URDF cannot hold.
#include <string>
#include <vector>

#include "star/ArmKinematicsInterface.hpp"
#include "star/Property.hpp"
#include "star/kdl_chain/UrdfChain.hpp"

namespace star::kinematics {

struct ChainProperties {
  VProperty<std::string> urdf{"Urdf", "prob3.urdf", "",
                              "URDF file, absolute or found on STAR_CFG_PATH"};
  VProperty<std::string> baseLink{"BaseLink", "base_link", "", "first link of the chain"};
  VProperty<std::string> tipLink{"TipLink", "tcp_link", "", "last link of the chain (the tool)"};
  VProperty<std::vector<double>> jointAcceleration{
      "JointAccelerationLimits",
      {2.61799, 2.61799, 4.36332, 3.49066, 3.49066, 6.98132},
      "rad/s^2",
      "per joint, base to tip (URDF has none; values from docs/prob3.md)",
      valid::allPositive()};
  // The maker gives no jerk limits: these let each joint reach its acceleration limit in 0.1 s
  // (ten driver periods), docs/kinematics.md says why.
  VProperty<std::vector<double>> jointJerk{
      "JointJerkLimits",
      {26.1799, 26.1799, 43.6332, 34.9066, 34.9066, 69.8132},
      "rad/s^3",
      "per joint, base to tip: how fast the acceleration may change (JOINT motions)",
      valid::allPositive()};

  void addTo(PropertySet& set) {
    set.add(urdf);
    set.add(baseLink);
    set.add(tipLink);
    set.add(jointAcceleration);
    set.add(jointJerk);
  }
};

// Loads the chain named by `chain` (Urdf found on STAR_CFG_PATH) and checks the acceleration
// and jerk limits against it; fills names and limits.
Expected<UrdfChain> loadChain(const ChainProperties& chain, std::vector<std::string>& names,
                              JointLimits& limits);

}  // namespace star::kinematics
