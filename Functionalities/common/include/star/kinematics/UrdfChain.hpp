#pragma once
// A KDL chain and its joint limits, read from a URDF (urdfdom + kdl_parser).
#include <kdl/chain.hpp>

#include <string>
#include <vector>

#include "star/Status.hpp"

namespace star::kinematics {

struct UrdfChain {
  KDL::Chain chain;
  std::vector<std::string> jointNames;  // the movable joints, base to tip
  std::vector<double> lower, upper, maxVelocity;
};

// Errors name the file and what is wrong: not parseable, no chain between the links, a joint
// without position or velocity limits.
Expected<UrdfChain> loadChainFromUrdf(const std::string& urdfPath, const std::string& baseLink,
                                      const std::string& tipLink);

}  // namespace star::kinematics
