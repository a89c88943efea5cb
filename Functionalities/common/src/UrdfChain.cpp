#include "star/kinematics/UrdfChain.hpp"

#include <urdf_parser/urdf_parser.h>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <cmath>

namespace star::kinematics {

namespace {
bool finite(const KDL::Frame& f) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(f.p(i))) return false;
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(f.M(i, k))) return false;
  }
  return true;
}
}  // namespace

Expected<UrdfChain> loadChainFromUrdf(const std::string& urdfPath, const std::string& baseLink,
                                      const std::string& tipLink) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(urdfPath);
  if (!model)
    return Status::Failure("URDF " + urdfPath +
                           ": urdfdom could not parse it (see its message above)");
  KDL::Tree tree;
  if (!kdl_parser::treeFromUrdfModel(*model, tree))
    return Status::Failure("URDF " + urdfPath + ": kdl_parser could not build a KDL tree");
  UrdfChain out;
  if (!tree.getChain(baseLink, tipLink, out.chain)) {
    std::string links;
    for (const auto& [name, link] : model->links_) links += (links.empty() ? "" : ", ") + name;
    return Status::Failure("URDF " + urdfPath + ": no chain from '" + baseLink + "' to '" +
                           tipLink + "' (links: " + links + ")");
  }
  for (const KDL::Segment& seg : out.chain.segments) {
    const KDL::Joint& j = seg.getJoint();
    const bool fixed = j.getType() == KDL::Joint::Fixed;
    urdf::JointConstSharedPtr uj = model->getJoint(j.getName());
    if (!fixed) {
      if (!uj || !uj->limits)
        return Status::Failure("URDF " + urdfPath + ": joint '" + j.getName() + "' has no <limit>");
      // An <axis> without xyz, or "0 0 0", reads as a zero axis, which KDL normalises to NaN
      // (found by fuzzing).
      const double axisLength =
          std::sqrt(uj->axis.x * uj->axis.x + uj->axis.y * uj->axis.y + uj->axis.z * uj->axis.z);
      if (!(axisLength > 1e-9) || !std::isfinite(axisLength))
        return Status::Failure("URDF " + urdfPath + ": joint '" + j.getName() +
                               "': its <axis xyz> is missing, zero or not finite");
    }
    // urdfdom takes "nan" and "1e999" as numbers: FK would be NaN for every configuration.
    if (!finite(seg.getFrameToTip()))
      return Status::Failure("URDF " + urdfPath + ": joint '" + j.getName() +
                             "': its <origin> is not finite");
    if (fixed) continue;
    if (!std::isfinite(uj->limits->lower) || !std::isfinite(uj->limits->upper) ||
        !std::isfinite(uj->limits->velocity))
      return Status::Failure("URDF " + urdfPath + ": joint '" + j.getName() +
                             "': its <limit> values must be finite");
    if (uj->type == urdf::Joint::CONTINUOUS)
      return Status::Failure("URDF " + urdfPath + ": joint '" + j.getName() +
                             "' is continuous; this plugin needs position limits");
    if (!(uj->limits->velocity > 0))
      return Status::Failure("URDF " + urdfPath + ": joint '" + j.getName() +
                             "' has no velocity limit");
    if (!(uj->limits->lower < uj->limits->upper))
      return Status::Failure("URDF " + urdfPath + ": joint '" + j.getName() +
                             "' has lower >= upper limit");
    out.jointNames.push_back(j.getName());
    out.lower.push_back(uj->limits->lower);
    out.upper.push_back(uj->limits->upper);
    out.maxVelocity.push_back(uj->limits->velocity);
  }
  if (out.jointNames.empty())
    return Status::Failure("URDF " + urdfPath + ": the chain from '" + baseLink + "' to '" +
                           tipLink + "' has no movable joint");
  return out;
}

}  // namespace star::kinematics

#include "star/Config.hpp"
#include "star/kinematics/PluginProperties.hpp"

namespace star::kinematics {

Expected<UrdfChain> loadChain(const ChainProperties& chain, std::vector<std::string>& names,
                              JointLimits& limits) {
  auto path = findConfigFile(chain.urdf());
  if (!path) return Status::Failure("property Urdf: " + path.reason());
  auto loaded = loadChainFromUrdf(path.value(), chain.baseLink(), chain.tipLink());
  if (!loaded) return loaded.status();
  const UrdfChain& c = loaded.value();
  const size_t n = c.jointNames.size();
  if (chain.jointAcceleration().size() != n)
    return Status::Failure("property JointAccelerationLimits has " +
                           std::to_string(chain.jointAcceleration().size()) +
                           " values, the chain has " + std::to_string(n) + " joints");
  for (double a : chain.jointAcceleration())
    if (!(a > 0)) return Status::Failure("property JointAccelerationLimits: values must be > 0");
  names = c.jointNames;
  limits = JointLimits{c.lower, c.upper, c.maxVelocity, chain.jointAcceleration()};
  return loaded;
}

}  // namespace star::kinematics
