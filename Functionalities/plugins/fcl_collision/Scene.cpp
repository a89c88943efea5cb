#include "Scene.hpp"

#include <tinyxml2.h>

#include <cmath>
#include <sstream>

#include "star/Property.hpp"
#include "star/XmlFile.hpp"

namespace star::collision {

namespace {

using tinyxml2::XMLElement;

constexpr double kMaxExtent = 1000;  // m

struct Reader {
  std::string file;

  std::string where(const XMLElement* e) const {
    const char* name = e->Attribute("name");
    return std::string("<") + e->Name() + (name ? std::string(" name=\"") + name + "\"" : "") + ">";
  }

  // `count` finite numbers in attribute `key` (or its default when absent and not required).
  Status numbers(const XMLElement* e, const char* key, size_t count, double* out,
                 bool required) const {
    const char* text = e->Attribute(key);
    if (!text) {
      if (required) return xmlFailure(file, e, where(e) + " needs attribute '" + key + "'");
      return Status::Ok();
    }
    std::istringstream is(text);
    std::string tok;
    size_t n = 0;
    while (is >> tok) {
      double v = 0;
      if (!PropertyCodec<double>::parse(tok, v).ok())
        return xmlFailure(
            file, e, where(e) + ": attribute '" + key + "': '" + tok + "' is not a finite number");
      if (n < count) out[n] = v;
      ++n;
    }
    if (n != count)
      return xmlFailure(file, e,
                        where(e) + ": attribute '" + key + "': expected " + std::to_string(count) +
                            " numbers, got " + std::to_string(n));
    return Status::Ok();
  }

  Status positive(const XMLElement* e, const char* key, const double* v, size_t count) const {
    for (size_t i = 0; i < count; ++i)
      if (!(v[i] > 0))
        return xmlFailure(file, e, where(e) + ": attribute '" + key + "': values must be > 0");
    return Status::Ok();
  }

  // A scene is a robot's cell: a size or a position past kMaxExtent is a typo, and squares of
  // values near 1e154 overflow the distance computations (a box of 1e154 m around the arm was
  // once taken for a start collision the motion moves apart from).
  Status withinCell(const XMLElement* e, const char* key, const double* v, size_t count) const {
    for (size_t i = 0; i < count; ++i)
      if (!(std::fabs(v[i]) <= kMaxExtent)) {
        std::ostringstream os;
        os << where(e) << ": attribute '" << key << "': " << v[i] << " m is beyond " << kMaxExtent
           << " m (a scene describes the robot's cell)";
        return xmlFailure(file, e, os.str());
      }
    return Status::Ok();
  }

  Status obstacle(const XMLElement* e, Obstacle& o) const {
    const std::string tag = e->Name();
    o.line = e->GetLineNum();
    Status s = Status::Ok();
    if (tag == "box") {
      o.kind = Obstacle::Kind::Box;
      s = checkXmlAttributes(file, e, {"name", "size", "xyz", "rpy"}, {"name"});
      if (s) s = numbers(e, "size", 3, o.size.data(), true);
      if (s) s = positive(e, "size", o.size.data(), 3);
    } else if (tag == "cylinder") {
      o.kind = Obstacle::Kind::Cylinder;
      s = checkXmlAttributes(file, e, {"name", "radius", "length", "xyz", "rpy"}, {"name"});
      if (s) s = numbers(e, "radius", 1, &o.size[0], true);
      if (s) s = positive(e, "radius", &o.size[0], 1);
      if (s) s = numbers(e, "length", 1, &o.size[1], true);
      if (s) s = positive(e, "length", &o.size[1], 1);
    } else if (tag == "sphere") {
      o.kind = Obstacle::Kind::Sphere;
      s = checkXmlAttributes(file, e, {"name", "radius", "xyz"}, {"name"});
      if (s) s = numbers(e, "radius", 1, &o.size[0], true);
      if (s) s = positive(e, "radius", &o.size[0], 1);
    } else if (tag == "halfspace") {
      o.kind = Obstacle::Kind::HalfSpace;
      s = checkXmlAttributes(file, e, {"name", "normal", "offset"}, {"name"});
      if (s) s = numbers(e, "normal", 3, o.normal.data(), true);
      if (s) s = numbers(e, "offset", 1, &o.offset, false);
      if (s) {
        const double len = std::sqrt(o.normal[0] * o.normal[0] + o.normal[1] * o.normal[1] +
                                     o.normal[2] * o.normal[2]);
        if (!(len > 1e-9))
          return xmlFailure(file, e, where(e) + ": attribute 'normal': must not be zero");
        for (double& c : o.normal) c /= len;
      }
    } else {
      return xmlFailure(
          file, e,
          "unknown element <" + tag + "> in <scene> (expected box, cylinder, sphere, halfspace)");
    }
    if (!s) return s;
    if (const XMLElement* inner = e->FirstChildElement())
      return xmlFailure(file, inner,
                        "<" + std::string(inner->Name()) + "> inside " + where(e) +
                            ": obstacles are elements of <scene> itself, and hold none");
    o.name = e->Attribute("name");
    if (o.name.empty()) return xmlFailure(file, e, where(e) + ": attribute 'name' is empty");
    if (o.kind != Obstacle::Kind::HalfSpace) {
      if (Status p = numbers(e, "xyz", 3, o.xyz.data(), false); !p) return p;
      if (o.kind != Obstacle::Kind::Sphere)
        if (Status p = numbers(e, "rpy", 3, o.rpy.data(), false); !p) return p;
      if (Status p = withinCell(e, "size", o.size.data(), o.kind == Obstacle::Kind::Box ? 3 : 2);
          !p)
        return p;
      if (Status p = withinCell(e, "xyz", o.xyz.data(), 3); !p) return p;
    } else if (Status p = withinCell(e, "offset", &o.offset, 1); !p) {
      return p;
    }
    return Status::Ok();
  }
};

}  // namespace

Expected<std::vector<Obstacle>> loadScene(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (Status s = loadXmlFile(doc, path); !s) return s;
  const Reader reader{path};
  const XMLElement* root = doc.RootElement();
  if (!root) return Status::Failure(path + ": empty scene file");
  if (std::string(root->Name()) != "scene")
    return xmlFailure(path, root,
                      std::string("root element must be <scene>, found <") + root->Name() + ">");
  if (Status s = checkXmlAttributes(path, root, {}, {}); !s) return s;
  std::vector<Obstacle> out;
  for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    Obstacle o;
    if (Status s = reader.obstacle(e, o); !s) return s;
    for (const Obstacle& other : out)
      if (other.name == o.name)
        return xmlFailure(path, e,
                          "obstacle name '" + o.name + "' is used twice (first at line " +
                              std::to_string(other.line) + ")");
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace star::collision
