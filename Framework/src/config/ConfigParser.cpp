// Reading cfg files and plugin cfg files into entries that say where each value came from.
#include "star/Config.hpp"

#include <tinyxml2.h>

#include "ConfigMerge.hpp"
#include "ConfigXml.hpp"
#include "star/Property.hpp"

namespace star {

namespace {

using tinyxml2::XMLElement;

struct Parser {
  std::string file;

  Status fail(const XMLElement* e, const std::string& what) const {
    return xmlFailure(file, e, what);
  }
  Source at(const XMLElement* e) const { return Source{file, e->GetLineNum()}; }

  Status checkAttributes(const XMLElement* e, std::initializer_list<const char*> allowed,
                         std::initializer_list<const char*> required) const {
    return checkXmlAttributes(file, e, allowed, required);
  }

  Status properties(const XMLElement* parent, std::vector<PropertyEntry>& out) const {
    for (const XMLElement* p = parent->FirstChildElement(); p; p = p->NextSiblingElement()) {
      if (std::string(p->Name()) != "property")
        return fail(p, std::string("unknown element <") + p->Name() + "> in <" + parent->Name() +
                           ">, expected <property>");
      if (Status s = checkAttributes(p, {"name", "value"}, {"name"}); !s) return s;
      if (p->FirstChildElement())
        return fail(
            p, std::string("property '") + p->Attribute("name") + "' must hold text, not elements");
      const char* v = p->Attribute("value") ? p->Attribute("value") : p->GetText();
      for (const auto& existing : out)
        if (existing.name == p->Attribute("name"))
          return fail(p, "property '" + existing.name + "' is given twice (first at line " +
                             std::to_string(existing.source.line) + ")");
      out.push_back(PropertyEntry{p->Attribute("name"), v ? v : "", at(p)});
    }
    return Status::Ok();
  }

  Status ports(const XMLElement* parent, const char* tag, std::vector<PortEntry>& out) const {
    const bool sub = std::string(tag) == "subscriber";
    for (const XMLElement* p = parent->FirstChildElement(); p; p = p->NextSiblingElement()) {
      if (std::string(p->Name()) != tag)
        return fail(p, std::string("unknown element <") + p->Name() + "> in <" + parent->Name() +
                           ">, expected <" + tag + ">");
      Status s =
          sub ? checkAttributes(p, {"name", "topic", "transport", "semantics", "initial"}, {"name"})
              : checkAttributes(p, {"name", "topic", "transport"}, {"name"});
      if (!s) return s;
      PortEntry e;
      e.name = p->Attribute("name");
      // An empty topic would otherwise read as "not given" and silently bind the default.
      if (const char* t = p->Attribute("topic");
          t && std::string(t).find_first_not_of(" \t\r\n") == std::string::npos)
        return fail(p, std::string("<") + tag + " name=\"" + e.name +
                           "\">: topic is empty (leave the attribute out for the default topic)");
      e.topic = p->Attribute("topic") ? p->Attribute("topic") : "";
      e.transport = p->Attribute("transport") ? p->Attribute("transport") : "";
      e.semantics = p->Attribute("semantics") ? p->Attribute("semantics") : "";
      e.initial = p->Attribute("initial") ? p->Attribute("initial") : "";
      e.source = at(p);
      out.push_back(std::move(e));
    }
    return Status::Ok();
  }

  Status functionalities(const XMLElement* parent, std::vector<FunctionalityEntry>& out) const {
    for (const XMLElement* f = parent->FirstChildElement(); f; f = f->NextSiblingElement()) {
      if (std::string(f->Name()) != "functionality")
        return fail(f, std::string("unknown element <") + f->Name() +
                           "> in <functionalities>, expected <functionality>");
      if (Status s = checkAttributes(f, {"name", "plugin", "cfg"}, {"name"}); !s) return s;
      FunctionalityEntry e;
      e.name = f->Attribute("name");
      e.plugin = f->Attribute("plugin") ? f->Attribute("plugin") : "";
      e.source = at(f);
      if (const char* included = f->Attribute("cfg")) {
        // The plugin's own file first; properties given here override it.
        auto path = findConfigFile(included, foldersAround(file));
        if (!path) return fail(f, "functionality '" + e.name + "': cfg: " + path.message());
        auto sub = parseFunctionalityConfig(path.value());
        if (!sub) return fail(f, "functionality '" + e.name + "': cfg: " + sub.message());
        if (e.plugin.empty()) e.plugin = sub->plugin;
        e.properties = sub->properties;
      }
      std::vector<PropertyEntry> own;
      if (Status s = properties(f, own); !s) return s;
      detail::mergeProperties(e.properties, own);
      out.push_back(std::move(e));
    }
    return Status::Ok();
  }

  Status activity(const XMLElement* a, ActivityEntry& out) const {
    if (Status s = checkAttributes(a, {"name"}, {"name"}); !s) return s;
    out.name = a->Attribute("name");
    out.source = at(a);
    for (const XMLElement* c = a->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string n = c->Name();
      Status s = Status::Ok();
      if (n == "properties")
        s = properties(c, out.properties);
      else if (n == "publishers")
        s = ports(c, "publisher", out.publishers);
      else if (n == "subscribers")
        s = ports(c, "subscriber", out.subscribers);
      else if (n == "functionalities")
        s = functionalities(c, out.functionalities);
      else
        s = fail(c, "unknown element <" + n + "> in activity '" + out.name +
                        "' (expected properties, publishers, subscribers, functionalities)");
      if (!s) return s;
    }
    return Status::Ok();
  }

  Expected<ComponentConfig> document(const tinyxml2::XMLDocument& doc) const {
    const XMLElement* root = doc.RootElement();
    if (!root) return Status::Failure(file + ":1: empty cfg file (no XML element)");
    if (std::string(root->Name()) != "component")
      return fail(root,
                  std::string("root element must be <component>, found <") + root->Name() + ">");
    if (Status s = checkAttributes(root, {"name"}, {"name"}); !s) return s;
    return component(*root);
  }

  // The children of a <component> element (its attributes are the caller's to check).
  Expected<ComponentConfig> component(const XMLElement& root) const {
    ComponentConfig cfg;
    cfg.name = root.Attribute("name") ? root.Attribute("name") : "";
    cfg.source = at(&root);
    for (const XMLElement* c = root.FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string n = c->Name();
      Status s = Status::Ok();
      if (n == "properties") {
        s = properties(c, cfg.properties);
      } else if (n == "functionalities") {
        s = functionalities(c, cfg.functionalities);
      } else if (n == "activity") {
        ActivityEntry a;
        s = activity(c, a);
        for (const auto& other : cfg.activities)
          if (s && other.name == a.name)
            s = fail(c, "activity '" + a.name + "' is configured twice");
        cfg.activities.push_back(std::move(a));
      } else {
        s = fail(c, "unknown element <" + n +
                        "> in <component> (expected properties, functionalities, activity)");
      }
      if (!s) return s;
    }
    return cfg;
  }
};

}  // namespace

Expected<FunctionalityConfig> parseFunctionalityConfig(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (Status s = loadXmlFile(doc, path); !s) return s;
  Parser parser{path};
  const XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "functionality")
    return parser.fail(root, "root element must be <functionality>");
  if (Status s = parser.checkAttributes(root, {"plugin"}, {}); !s) return s;
  FunctionalityConfig cfg;
  cfg.plugin = root->Attribute("plugin") ? root->Attribute("plugin") : "";
  if (Status s = parser.properties(root, cfg.properties); !s) return s;
  // A file a property names (Urdf, Scene) is also looked for beside this file, as a cfg file
  // named by another is: found only there, the property gets its path. The plugin resolves
  // the name itself and knows nothing of this file.
  for (PropertyEntry& e : cfg.properties) {
    if (e.value.empty() || e.value[0] == '/' || findConfigFile(e.value)) continue;
    if (auto beside = findConfigFile(e.value, foldersAround(path))) e.value = beside.value();
  }
  return cfg;
}

Expected<ComponentConfig> parseComponentConfig(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (Status s = loadXmlFile(doc, path); !s) return s;
  return Parser{path}.document(doc);
}

Expected<ComponentConfig> parseComponentConfigText(const std::string& xml,
                                                   const std::string& nameForErrors) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    return detail::malformedXml(doc, nameForErrors);
  return Parser{nameForErrors}.document(doc);
}

Expected<ComponentConfig> detail::parseComponentElement(const tinyxml2::XMLElement& element,
                                                        const std::string& file) {
  return Parser{file}.component(element);
}

Expected<TransportEntry> detail::parseTransportElement(const tinyxml2::XMLElement& element,
                                                       const std::string& file) {
  const Parser parser{file};
  if (Status s = parser.checkAttributes(&element, {"name"}, {"name"}); !s) return s;
  TransportEntry entry{element.Attribute("name"), parser.at(&element), {}};
  if (Status s = parser.properties(&element, entry.properties); !s) return s;
  return entry;
}

}  // namespace star
