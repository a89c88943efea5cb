#pragma once
// A KDL chain and its joint limits, read from a URDF (urdfdom + kdl_parser).
#include <urdf_model/model.h>
#include <urdf_world/types.h>
#include <kdl/chain.hpp>

#include <string>
#include <vector>

#include "star/Status.hpp"

namespace star::kinematics {

struct UrdfChain {
  KDL::Chain chain;
  std::vector<std::string> jointNames;            // the movable joints, base to tip
  std::vector<double> lower, upper, maxVelocity;  // empty when read with UrdfLimits::Ignored
};

// Whether the chain's joint limits are read from the URDF. Kinematics needs them; a collision
// model needs only geometry, and takes a joint's limits from the kinematics, so that an arm's
// limits are written once (in whichever file the kinematics plugin reads them from).
enum class UrdfLimits { Required, Ignored };

// Joint origins farther than this from their parent link are refused: no arm is a kilometre
// long, and such a value (1e308) makes every pose unreachable with a message blaming the goal.
inline constexpr double kMaxJointOffset_m = 1e3;

// Parses a URDF and checks its joint graph, which urdfdom does not do fully: one root link,
// every link the child of at most one joint, no cycle. A graph that fails these would send
// kdl_parser into endless recursion (a segfault). Every plugin that reads a URDF goes through
// here. Errors name the file and the links or joints involved.
Expected<urdf::ModelInterfaceSharedPtr> loadUrdfModel(const std::string& urdfPath);

// "URDF FILE:LINE: " for a refusal about the URDF: the line of joint `joint`'s element, or of
// the <robot> element when `joint` is empty or not there.
std::string urdfWhere(const std::string& urdfPath, const std::string& joint = "");

// Errors name the file and what is wrong: not parseable, a broken joint graph, BaseLink or
// TipLink missing, BaseLink not an ancestor of TipLink (e.g. the two swapped), a joint that is
// not revolute, without position or velocity limits (with UrdfLimits::Required; Ignored also
// takes continuous joints), or with an absurd origin.
Expected<UrdfChain> loadChainFromUrdf(const std::string& urdfPath, const std::string& baseLink,
                                      const std::string& tipLink,
                                      UrdfLimits limits = UrdfLimits::Required);

}  // namespace star::kinematics
