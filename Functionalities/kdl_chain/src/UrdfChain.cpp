#include "star/kdl_chain/UrdfChain.hpp"

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "star/XmlFile.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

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

// The text of a URDF file, read as every file STAR opens by name (a FIFO is refused, not waited
// on). A DOCTYPE (and with it any entity) is refused by name: urdfdom's parser takes neither,
// and the file was called one without a <robot> element.
Expected<std::string> urdfText(const std::string& path) {
  auto text = readRegularFile(path, "URDF");
  if (!text) return Status::Failure("URDF " + text.message());
  const std::string& t = text.value();
  auto lineOf = [&t](size_t at) {
    return std::to_string(1 + std::count(t.begin(), t.begin() + static_cast<long>(at), '\n'));
  };
  // Declarations outside comments and CDATA: entities can only be declared in a DOCTYPE.
  for (size_t at = t.find("<!"); at != std::string::npos; at = t.find("<!", at + 2)) {
    const char* close = t.compare(at, 4, "<!--") == 0        ? "-->"
                        : t.compare(at, 9, "<![CDATA[") == 0 ? "]]>"
                                                             : nullptr;
    if (close) {
      at = t.find(close, at);
      if (at == std::string::npos) break;  // unterminated: the XML parser says where
      continue;
    }
    if (t.compare(at, 9, "<!DOCTYPE") == 0 || t.compare(at, 8, "<!ENTITY") == 0)
      return Status::Failure("URDF " + path + ":" + lineOf(at) + ": " +
                             t.substr(at + 2, t[at + 2] == 'D' ? 7 : 6) +
                             " is not accepted in a URDF: no DOCTYPE, no entities (write the "
                             "values out)");
  }
  return text;
}

// Where each <joint> and <link> of a URDF file stands, so that every refusal can say
// "URDF FILE:LINE:" as the cfg errors do (urdfdom keeps no line numbers). Read with tinyxml2;
// a text it cannot parse has its error line instead.
struct UrdfLines {
  std::string file;
  int robot = 1, xmlError = 0;
  std::map<std::string, int> joints, links;

  UrdfLines(const std::string& path, const std::string& text) : file(path) {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
      xmlError = doc.ErrorLineNum() > 0 ? doc.ErrorLineNum() : 1;
      return;
    }
    const tinyxml2::XMLElement* root = doc.RootElement();
    if (!root) return;
    robot = root->GetLineNum();
    for (const tinyxml2::XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement())
      if (const char* name = e->Attribute("name")) {
        const std::string tag = e->Name();
        if (tag == "joint") joints.emplace(name, e->GetLineNum());
        if (tag == "link") links.emplace(name, e->GetLineNum());
      }
  }
  // For a file that is not read again (urdfWhere): its lines, or none if it cannot be read.
  explicit UrdfLines(const std::string& path)
      : UrdfLines(path, readRegularFile(path, "URDF").value_or(std::string())) {}
  std::string at(int line) const { return "URDF " + file + ":" + std::to_string(line) + ": "; }
  std::string atRobot() const { return at(robot); }
  std::string atJoint(const std::string& name) const {
    auto it = joints.find(name);
    return at(it != joints.end() ? it->second : robot);
  }
  std::string atLink(const std::string& name) const {
    auto it = links.find(name);
    return at(it != links.end() ? it->second : robot);
  }
};

std::string listLinks(const urdf::ModelInterface& model) {
  std::string links;
  for (const auto& [name, link] : model.links_) links += (links.empty() ? "" : ", ") + name;
  return links;
}
}  // namespace

std::string urdfWhere(const std::string& urdfPath, const std::string& joint) {
  const UrdfLines lines(urdfPath);
  return joint.empty() ? lines.atRobot() : lines.atJoint(joint);
}

namespace {

// Deeper joint graphs are refused before kdl_parser sees them: it recurses once per joint, and
// 10,000 links deep overflowed the stack (SIGSEGV). An arm has tens of joints.
constexpr size_t kMaxUrdfDepth = 1000;

// One parent per link (the checks before made sure) and one root: a loop is a walk up the
// parents that meets itself, a link too deep one that climbs more than kMaxUrdfDepth joints.
// Each link is walked once (its depth is kept), so this is linear in the number of links.
Status checkLoopsAndDepth(const std::map<std::string, const urdf::Joint*>& parentJoint,
                          const UrdfLines& lines) {
  constexpr size_t kOnPath = static_cast<size_t>(-1);
  std::map<std::string, size_t> depth;  // joints from the root; kOnPath while being walked
  std::vector<std::string> path;
  for (const auto& entry : parentJoint) {
    path.clear();
    std::string link = entry.first;
    size_t base = 0;  // the depth of the first link above the path that is known (root: 0)
    for (;;) {
      if (auto known = depth.find(link); known != depth.end()) {
        if (known->second == kOnPath) {
          const urdf::Joint* up = parentJoint.at(link);
          return Status::Failure(lines.atJoint(up->name) + "the joints form a loop through link '" +
                                 link + "' (joint '" + up->name + "' leads back to it)");
        }
        base = known->second;
        break;
      }
      auto up = parentJoint.find(link);
      if (up == parentJoint.end()) break;  // the root
      depth[link] = kOnPath;
      path.push_back(link);
      link = up->second->parent_link_name;
    }
    for (size_t i = path.size(); i-- > 0;) {
      const size_t d = base + (path.size() - i);
      if (d > kMaxUrdfDepth) {
        const urdf::Joint* j = parentJoint.at(path[i]);
        return Status::Failure(lines.atJoint(j->name) + "link '" + path[i] + "' is " +
                               std::to_string(d) + " joints below the root link: more than " +
                               std::to_string(kMaxUrdfDepth) +
                               " (the URDF depth limit; an arm has tens of joints)");
      }
      depth[path[i]] = d;
    }
  }
  return Status::Ok();
}

}  // namespace

Expected<urdf::ModelInterfaceSharedPtr> loadUrdfModel(const std::string& urdfPath) {
  auto text = urdfText(urdfPath);
  if (!text) return text.status();
  const UrdfLines lines(urdfPath, text.value());
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text.value());
  if (!model)
    return Status::Failure(lines.at(lines.xmlError ? lines.xmlError : lines.robot) +
                           (lines.xmlError ? "malformed XML" : "urdfdom could not parse it") +
                           " (see its message above)");
  const std::string where = lines.atRobot();
  // The joint graph from the joints themselves: urdfdom's link tree keeps only the last parent
  // it saw for a link, so a second parent (and with it a loop) is invisible there.
  std::map<std::string, const urdf::Joint*> parentJoint;  // child link -> the joint into it
  for (const auto& [name, joint] : model->joints_) {
    if (!joint) continue;
    if (joint->parent_link_name == joint->child_link_name)
      return Status::Failure(lines.atJoint(name) + "joint '" + name + "' has link '" +
                             joint->child_link_name +
                             "' as both its parent and its child (a loop)");
    for (const std::string* link : {&joint->parent_link_name, &joint->child_link_name})
      if (!model->getLink(*link))
        return Status::Failure(lines.atJoint(name) + "joint '" + name + "' names link '" + *link +
                               "', which does not exist");
    auto [it, inserted] = parentJoint.emplace(joint->child_link_name, joint.get());
    if (!inserted)
      return Status::Failure(lines.atJoint(name) + "link '" + joint->child_link_name +
                             "' is the child of two joints ('" + it->second->name + "' and '" +
                             name + "'): a loop, or a link attached twice; a URDF must be a tree");
  }
  std::vector<std::string> roots;
  for (const auto& [name, link] : model->links_)
    if (!parentJoint.count(name)) roots.push_back(name);
  if (roots.size() != 1) {
    std::string names;
    for (const auto& r : roots) names += (names.empty() ? "'" : ", '") + r + "'";
    return Status::Failure(
        where + (roots.empty() ? std::string("no root link (every link has a parent: a loop)")
                               : "more than one root link (" + names +
                                     "); every link but one needs a parent joint"));
  }
  if (Status bad = checkLoopsAndDepth(parentJoint, lines); !bad) return bad;
  return model;
}

namespace {

// Both links exist, and BaseLink is an ancestor of TipLink: KDL would otherwise build a chain
// through the common root (swapped links give a chain that runs backwards, which fails later as
// "did not converge" instead of saying what is wrong).
Status checkBaseAndTip(const urdf::ModelInterface& model, const std::string& baseLink,
                       const std::string& tipLink, const std::string& where) {
  for (const auto& [property, link] :
       {std::pair<const char*, const std::string*>{"BaseLink", &baseLink}, {"TipLink", &tipLink}})
    if (!model.getLink(*link))
      return Status::Failure(where + "there is no link '" + *link + "' (property " + property +
                             "; links: " + listLinks(model) + ")");
  for (urdf::LinkConstSharedPtr l = model.getLink(tipLink); l; l = l->getParent())
    if (l->name == baseLink) return Status::Ok();
  bool swapped = false;
  for (urdf::LinkConstSharedPtr l = model.getLink(baseLink); l; l = l->getParent())
    if (l->name == tipLink) swapped = true;
  return Status::Failure(where + "TipLink '" + tipLink + "' is not below BaseLink '" + baseLink +
                         "'" +
                         (swapped ? " (it is above it: are BaseLink and TipLink swapped?)"
                                  : " (they are on different branches of the tree)"));
}

// A joint of a kind the plugins can move: revolute or fixed, independent, and (if movable) with
// an axis and, unless `limits` says otherwise, a <limit>. `uj` is the URDF's joint, if any.
Status checkJointKind(const urdf::Joint* uj, const std::string& name, bool fixed, UrdfLimits limits,
                      const UrdfLines& lines) {
  // kdl_parser turns planar and floating joints into fixed ones without a word, and a
  // prismatic joint would be read in metres where every limit and message here says rad.
  if (uj && uj->type != urdf::Joint::REVOLUTE && uj->type != urdf::Joint::CONTINUOUS &&
      uj->type != urdf::Joint::FIXED) {
    static const char* const kinds[] = {"unknown",  "revolute", "continuous", "prismatic",
                                        "floating", "planar",   "fixed"};
    const auto t = static_cast<size_t>(uj->type);
    return Status::Failure(lines.atJoint(name) + "joint '" + name + "' is " +
                           (t < 7 ? kinds[t] : "of an unknown type") +
                           "; the kinematics plugins take revolute and fixed joints only");
  }
  // A mimic joint follows another one; planned as a free joint, it would be sent where the
  // robot cannot put it.
  if (uj && uj->mimic)
    return Status::Failure(lines.atJoint(name) + "joint '" + name + "' mimics joint '" +
                           uj->mimic->joint_name +
                           "'; the kinematics plugins take independent joints only");
  if (fixed) return Status::Ok();
  if (!uj || (limits == UrdfLimits::Required && !uj->limits))
    return Status::Failure(lines.atJoint(name) + "joint '" + name + "' has no <limit>");
  // An <axis> without xyz, or "0 0 0", reads as a zero axis, which KDL normalises to NaN
  // (found by fuzzing).
  const double axisLength =
      std::sqrt(uj->axis.x * uj->axis.x + uj->axis.y * uj->axis.y + uj->axis.z * uj->axis.z);
  if (!(axisLength > 1e-9) || !std::isfinite(axisLength))
    return Status::Failure(lines.atJoint(name) + "joint '" + name +
                           "': its <axis xyz> is missing, zero or not finite");
  return Status::Ok();
}

// urdfdom takes "nan" and "1e999" as numbers: FK would be NaN for every configuration. An
// offset of kilometres is no arm's either.
Status checkJointOrigin(const KDL::Segment& seg, const UrdfLines& lines) {
  const std::string& name = seg.getJoint().getName();
  if (!finite(seg.getFrameToTip()))
    return Status::Failure(lines.atJoint(name) + "joint '" + name +
                           "': its <origin> is not finite");
  for (int i = 0; i < 3; ++i)
    if (std::fabs(seg.getFrameToTip().p(i)) > kMaxJointOffset_m) {
      std::ostringstream os;
      os << lines.atJoint(name) << "joint '" << name << "': its <origin xyz> puts it "
         << seg.getFrameToTip().p(i) << " m from its parent link along "
         << "xyz"[i] << " (more than " << kMaxJointOffset_m << " m: not an arm's dimension)";
      return Status::Failure(os.str());
    }
  return Status::Ok();
}

// A movable joint's <limit>, checked, appended to `out` with its name.
Status appendJointLimits(const urdf::Joint& uj, const UrdfLines& lines, UrdfChain& out) {
  const std::string& name = uj.name;
  if (!std::isfinite(uj.limits->lower) || !std::isfinite(uj.limits->upper) ||
      !std::isfinite(uj.limits->velocity))
    return Status::Failure(lines.atJoint(name) + "joint '" + name +
                           "': its <limit> values must be finite");
  if (uj.type == urdf::Joint::CONTINUOUS)
    return Status::Failure(lines.atJoint(name) + "joint '" + name +
                           "' is continuous; this plugin needs position limits");
  if (!(uj.limits->velocity > 0))
    return Status::Failure(lines.atJoint(name) + "joint '" + name + "' has no velocity limit");
  if (!(uj.limits->lower < uj.limits->upper))
    return Status::Failure(lines.atJoint(name) + "joint '" + name + "' has lower >= upper limit");
  out.jointNames.push_back(name);
  out.lower.push_back(uj.limits->lower);
  out.upper.push_back(uj.limits->upper);
  out.maxVelocity.push_back(uj.limits->velocity);
  return Status::Ok();
}

}  // namespace

Expected<UrdfChain> loadChainFromUrdf(const std::string& urdfPath, const std::string& baseLink,
                                      const std::string& tipLink, UrdfLimits limits) {
  auto loaded = loadUrdfModel(urdfPath);
  if (!loaded) return loaded.status();
  const urdf::ModelInterface* model = loaded.value().get();
  const UrdfLines lines(urdfPath);  // the file was read whole and checked above
  const std::string where = lines.atRobot();
  if (Status bad = checkBaseAndTip(*model, baseLink, tipLink, where); !bad) return bad;
  KDL::Tree tree;
  if (!kdl_parser::treeFromUrdfModel(*model, tree))
    return Status::Failure(where + "kdl_parser could not build a KDL tree");
  UrdfChain out;
  if (!tree.getChain(baseLink, tipLink, out.chain)) {
    return Status::Failure(where + "no chain from '" + baseLink + "' to '" + tipLink +
                           "' (links: " + listLinks(*model) + ")");
  }
  for (const KDL::Segment& seg : out.chain.segments) {
    const KDL::Joint& j = seg.getJoint();
    const bool fixed = j.getType() == KDL::Joint::Fixed;
    urdf::JointConstSharedPtr uj = model->getJoint(j.getName());
    if (Status bad = checkJointKind(uj.get(), j.getName(), fixed, limits, lines); !bad) return bad;
    if (Status bad = checkJointOrigin(seg, lines); !bad) return bad;
    if (fixed) continue;
    if (limits == UrdfLimits::Ignored) {
      out.jointNames.push_back(j.getName());
      continue;
    }
    if (Status bad = appendJointLimits(*uj, lines, out); !bad) return bad;
  }
  if (out.jointNames.empty())
    return Status::Failure(where + "the chain from '" + baseLink + "' to '" + tipLink +
                           "' has no movable joint");
  return out;
}

}  // namespace star::kinematics

#include "star/Config.hpp"
#include "star/kdl_chain/ChainProperties.hpp"

namespace star::kinematics {

Expected<UrdfChain> loadChain(const ChainProperties& chain, std::vector<std::string>& names,
                              JointLimits& limits) {
  auto path = findConfigFile(chain.urdf());
  if (!path) return Status::Failure("property Urdf: " + path.message());
  auto loaded = loadChainFromUrdf(path.value(), chain.baseLink(), chain.tipLink());
  if (!loaded) return loaded.status();
  const UrdfChain& c = loaded.value();
  const size_t n = c.jointNames.size();
  // One value per joint; each finite and > 0 is their validator's (valid::allPositive), checked
  // whenever they are set.
  for (const VProperty<std::vector<double>>* p : {&chain.jointAcceleration, &chain.jointJerk})
    if (p->get().size() != n)
      return Status::Failure("property " + p->name() + " has " + std::to_string(p->get().size()) +
                             " values, the chain has " + std::to_string(n) + " joints");
  names = c.jointNames;
  limits =
      JointLimits{c.lower, c.upper, c.maxVelocity, chain.jointAcceleration(), chain.jointJerk()};
  return loaded;
}

}  // namespace star::kinematics
