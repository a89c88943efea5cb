// Every way one cfg is laid over another: a deployment's layer over a cfg file (mergeConfig),
// a <functionality>'s own properties over its cfg file's, the --set overrides (a layer each),
// and a slot's entries merged into the properties its plugin gets.
#include "ConfigMerge.hpp"

#include <algorithm>
#include <sstream>

namespace star {

void upsertProperty(std::vector<PropertyEntry>& list, PropertyEntry entry) {
  for (PropertyEntry& existing : list)
    if (existing.name == entry.name) {
      existing = std::move(entry);
      return;
    }
  list.push_back(std::move(entry));
}

namespace {

template <class Entry>
Entry* findByName(std::vector<Entry>& entries, const std::string& name) {
  for (Entry& e : entries)
    if (e.name == name) return &e;
  return nullptr;
}

void mergeFunctionalities(std::vector<FunctionalityEntry>& base,
                          const std::vector<FunctionalityEntry>& layer) {
  for (const FunctionalityEntry& f : layer) {
    FunctionalityEntry* b = findByName(base, f.name);
    if (!b)
      base.push_back(f);
    else if (!f.plugin.empty())
      *b = f;  // another plugin: the old one's properties would not fit it
    else
      detail::mergeProperties(b->properties, f.properties);
  }
}

void mergePorts(std::vector<PortEntry>& base, const std::vector<PortEntry>& layer) {
  for (const PortEntry& p : layer) {
    PortEntry* b = findByName(base, p.name);
    if (!b) {
      base.push_back(p);
      continue;
    }
    for (auto field :
         {&PortEntry::topic, &PortEntry::transport, &PortEntry::semantics, &PortEntry::initial})
      if (!(p.*field).empty()) b->*field = p.*field;
    b->source = p.source;
  }
}

}  // namespace

void mergeConfig(ComponentConfig& base, const ComponentConfig& layer) {
  detail::mergeProperties(base.properties, layer.properties);
  mergeFunctionalities(base.functionalities, layer.functionalities);
  for (const ActivityEntry& a : layer.activities) {
    ActivityEntry* b = findByName(base.activities, a.name);
    if (!b) {
      base.activities.push_back(a);
      continue;
    }
    detail::mergeProperties(b->properties, a.properties);
    mergePorts(b->publishers, a.publishers);
    mergePorts(b->subscribers, a.subscribers);
    mergeFunctionalities(b->functionalities, a.functionalities);
  }
}

Expected<Override> parseOverride(const std::string& text) {
  const size_t eq = text.find('=');
  const std::string bad = "--set '" + text + "': ";
  if (eq == std::string::npos) return Status::Failure(bad + "expected Component.Property=VALUE");
  Override o;
  o.text = text;
  o.value = text.substr(eq + 1);
  std::stringstream ss(text.substr(0, eq));
  std::string part;
  std::vector<std::string> parts;
  while (std::getline(ss, part, '.')) {
    if (part.empty()) return Status::Failure(bad + "empty name in the property path");
    parts.push_back(part);
  }
  if (parts.size() < 2 || parts.size() > 3)
    return Status::Failure(bad +
                           "expected Component.Property or Component.Activity.Property "
                           "(or Component.Functionality.Property)");
  o.component = parts[0];
  o.path.assign(parts.begin() + 1, parts.end());
  return o;
}

}  // namespace star

namespace star::detail {

VariantActivity* findActivity(const std::vector<VariantActivity*>& activities,
                              const std::string& name) {
  for (VariantActivity* a : activities)
    if (a->name() == name) return a;
  return nullptr;
}

const ActivityEntry* findActivityEntry(const ComponentConfig& cfg, const std::string& activity) {
  for (const ActivityEntry& ae : cfg.activities)
    if (ae.name == activity) return &ae;
  return nullptr;
}

void mergeProperties(std::vector<PropertyEntry>& base, const std::vector<PropertyEntry>& layer) {
  for (const PropertyEntry& p : layer) upsertProperty(base, p);
}

std::vector<PropertyEntry> mergedByName(const std::vector<PropertyEntry>& entries) {
  std::vector<PropertyEntry> out;
  mergeProperties(out, entries);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}

namespace {

// One --set override as a layer of its own (one property of the component, an activity or a
// component-level functionality entry), or why it names nothing the component has.
Expected<ComponentConfig> overrideLayer(const Override& o, const std::string& component,
                                        const std::vector<VariantActivity*>& activities) {
  const Source src{"--set " + o.text, 0};
  ComponentConfig layer;
  if (o.path.size() == 1) {
    layer.properties.push_back(PropertyEntry{o.path[0], o.value, src});
    return layer;
  }
  const std::string& owner = o.path[0];
  const PropertyEntry entry{o.path[1], o.value, src};
  if (findActivity(activities, owner)) {
    layer.activities.push_back(ActivityEntry{owner, src, {entry}, {}, {}, {}});
    return layer;
  }
  bool isSlot = false;
  for (VariantActivity* a : activities) isSlot = isSlot || a->findFunctionality(owner);
  if (!isSlot) {
    std::string known;
    for (VariantActivity* a : activities) {
      known += (known.empty() ? "" : ", ") + a->name();
      for (FunctionalitySlot* f : a->functionalities()) known += ", " + f->name();
    }
    return Status::Failure(src.text() + ": component '" + component +
                           "' has no activity or functionality '" + owner + "' (it has: " + known +
                           ")");
  }
  layer.functionalities.push_back(FunctionalityEntry{owner, "", src, {entry}});
  return layer;
}

}  // namespace

Expected<ComponentConfig> withOverrides(const ComponentConfig& cfgIn,
                                        const std::vector<Override>& overrides,
                                        const std::string& component,
                                        const std::vector<VariantActivity*>& activities) {
  ComponentConfig cfg = cfgIn;
  for (const Override& o : overrides) {
    if (o.component != component) continue;
    auto layer = overrideLayer(o, component, activities);
    if (!layer) return layer.status();
    mergeConfig(cfg, layer.value());
  }
  return cfg;
}

SlotConfig slotConfig(const ComponentConfig& cfg, const VariantActivity& a,
                      const FunctionalitySlot& slot) {
  SlotConfig out{
      slot.defaultPlugin(), Source{cfg.source.file + " (default of " + a.path() + ")", 0}, {}};
  for (const ActivityEntry& ae : cfg.activities)
    if (ae.name == a.name())
      for (const FunctionalityEntry& fe : ae.functionalities)
        if (fe.name == slot.name()) out.entries.push_back(&fe);
  for (const FunctionalityEntry& fe : cfg.functionalities)
    if (fe.name == slot.name()) out.entries.push_back(&fe);
  for (const FunctionalityEntry* fe : out.entries)
    if (!fe->plugin.empty()) {
      out.plugin = fe->plugin;
      out.pluginSource = fe->source;
    }
  return out;
}

std::vector<PropertyEntry> mergedProperties(const std::vector<const FunctionalityEntry*>& entries) {
  std::vector<PropertyEntry> all;
  for (const FunctionalityEntry* fe : entries)
    all.insert(all.end(), fe->properties.begin(), fe->properties.end());
  return mergedByName(all);
}

}  // namespace star::detail
