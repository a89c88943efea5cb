#include "Configurator.hpp"

#include <algorithm>
#include <sstream>

#include "star/PluginSetup.hpp"
#include "star/Runtime.hpp"
#include "star/XmlFile.hpp"

namespace star::detail {

namespace {

// What a file holds now (its whole text: input files are small cfg files), or a mark that it
// cannot be read. Read as every file is (readRegularFile): a file swapped for a FIFO must not
// block a SIGHUP reload.
std::string fingerprint(const std::string& path) {
  auto text = readRegularFile(path, "input file");
  return text ? text.value() : "\x01unreadable: " + text.message();
}

FunctionalitySlot::Inputs inputsOf(const Functionality& f) {
  FunctionalitySlot::Inputs out;
  for (const std::string& p : f.inputFiles()) out.emplace_back(p, fingerprint(p));
  return out;
}

bool inputsChanged(const FunctionalitySlot& slot) {
  for (const auto& [path, was] : slot.inputs())
    if (fingerprint(path) != was) return true;
  return false;
}

bool sameValues(const std::vector<PropertyEntry>& a, const std::vector<PropertyEntry>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const auto& x, const auto& y) {
    return x.name == y.name && x.value == y.value;
  });
}

bool samePorts(const std::vector<PortEntry>& a, const std::vector<PortEntry>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const auto& x, const auto& y) {
    return x.name == y.name && x.topic == y.topic && x.transport == y.transport &&
           x.semantics == y.semantics && x.initial == y.initial;
  });
}

// Where the cfg binds a port (its file and line), for errors found after binding.
std::string whereBound(const ComponentConfig& cfg, const VariantActivity& a, const PortBase& p) {
  for (const ActivityEntry& ae : cfg.activities) {
    if (ae.name != a.name()) continue;
    const bool sub = p.direction() == PortBase::Direction::Subscriber;
    for (const PortEntry& pe : sub ? ae.subscribers : ae.publishers)
      if (pe.name == p.name()) return pe.source.text();
  }
  return cfg.source.file;
}

// Binds the ports `entries` name: topic, transport and, for subscribers, semantics and initial.
Status bindPorts(VariantActivity& a, const std::vector<PortEntry>& entries, bool subscribers,
                 const std::string& owner) {
  for (const PortEntry& pe : entries) {
    PortBase* port = a.findPort(
        pe.name, subscribers ? PortBase::Direction::Subscriber : PortBase::Direction::Publisher);
    if (!port)
      return Status::Failure(pe.source.text() + ": " + owner + " has no " +
                             (subscribers ? "subscriber" : "publisher") + " '" + pe.name + "'");
    port->bind(pe.topic.empty() ? port->topic() : pe.topic,
               pe.transport.empty() ? port->transport() : pe.transport);
    if (!pe.semantics.empty()) {
      auto sem = Semantics::parse(pe.semantics);
      if (!sem)
        return Status::Failure(pe.source.text() + ": subscriber '" + pe.name +
                               "': " + sem.message());
      static_cast<SubscriberBase*>(port)->setSemantics(sem.value());
    }
    if (!pe.initial.empty()) {
      auto initial = parseInitial(pe.initial);
      if (!initial)
        return Status::Failure(pe.source.text() + ": subscriber '" + pe.name +
                               "': " + initial.message());
      static_cast<SubscriberBase*>(port)->setInitial(initial.value());
    }
  }
  return Status::Ok();
}

}  // namespace

Status checkRequired(const PropertySet& set, const std::string& owner, const Source& where) {
  const std::string at = where.file.empty() ? "" : where.text() + ": ";
  for (const PropertyBase* p : set.all())
    if (p->required() && !p->isSet())
      return Status::Failure(at + "required property '" + p->name() + "' of " + owner +
                             " is not set (" + p->doc() + ")");
  return Status::Ok();
}

Status checkCfgName(const ComponentConfig& cfg, const std::string& component) {
  if (cfg.name == component) return Status::Ok();
  return Status::Failure(cfg.source.text() + ": cfg is for component '" + cfg.name +
                         "', but it is deployed as '" + component + "'");
}

ReloadPlan planReload(const ComponentConfig& applied, const ComponentConfig& next,
                      const std::string& component, const std::vector<VariantActivity*>& activities,
                      const std::function<bool(const std::string&)>& swappable) {
  ReloadPlan plan;
  for (VariantActivity* a : activities) {
    for (FunctionalitySlot* slot : a->functionalities()) {
      const SlotConfig before = slotConfig(applied, *a, *slot);
      const SlotConfig after = slotConfig(next, *a, *slot);
      std::vector<PropertyEntry> props = mergedProperties(after.entries);
      if (before.plugin == after.plugin && sameValues(mergedProperties(before.entries), props) &&
          !inputsChanged(*slot))
        continue;
      if (!swappable(slot->name())) {
        plan.needRestart.push_back(a->path() + "." + slot->name() +
                                   ": plugin or properties (not swapped at run time)");
        plan.complete = false;
        continue;
      }
      plan.swaps.push_back(ReloadPlan::Swap{
          a->name(),
          FunctionalityEntry{slot->name(), after.plugin, after.pluginSource, std::move(props)}});
    }
  }
  if (!sameValues(mergedByName(applied.properties), mergedByName(next.properties)))
    plan.needRestart.push_back(component + ": component properties");
  for (VariantActivity* a : activities) {
    const ActivityEntry none{};
    const ActivityEntry* was = findActivityEntry(applied, a->name());
    const ActivityEntry* is = findActivityEntry(next, a->name());
    const ActivityEntry& w = was ? *was : none;
    const ActivityEntry& i = is ? *is : none;
    if (!sameValues(mergedByName(w.properties), mergedByName(i.properties)))
      plan.needRestart.push_back(a->path() + ": properties");
    if (!samePorts(w.publishers, i.publishers) || !samePorts(w.subscribers, i.subscribers))
      plan.needRestart.push_back(a->path() + ": ports");
  }
  return plan;
}

void recordReload(ComponentConfig& applied, const ComponentConfig& next) {
  applied.functionalities = next.functionalities;
  for (ActivityEntry& ae : applied.activities) {
    const ActivityEntry* is = findActivityEntry(next, ae.name);
    ae.functionalities = is ? is->functionalities : std::vector<FunctionalityEntry>{};
  }
  for (const ActivityEntry& ae : next.activities)
    if (!findActivityEntry(applied, ae.name))
      applied.activities.push_back(
          ActivityEntry{ae.name, ae.source, {}, {}, {}, ae.functionalities});
}

Status Configurator::apply(const ComponentConfig& cfgIn, const std::vector<Override>& overrides,
                           Runtime& runtime) {
  if (Status s = checkCfgName(cfgIn, target_.name); !s) return s;
  auto cfg = withOverrides(cfgIn, overrides, target_.name, target_.activities);
  if (!cfg) return cfg.status();
  runtime_ = &runtime;
  for (PropertyBase* p : target_.properties.all()) p->resetToDefault();
  for (VariantActivity* a : target_.activities)
    for (PropertyBase* p : a->properties().all()) p->resetToDefault();
  Status s = applyEntries(cfg.value());
  if (s) s = makeFunctionalities(cfg.value());
  if (s) s = connectPorts(cfg.value());
  if (!s) {
    release();
    return s;
  }
  applied_ = std::move(cfg.value());
  return Status::Ok();
}

std::string Configurator::propertyElsewhere(const ComponentConfig& cfg) const {
  const PropertySet& own = target_.properties;
  const std::string& component = target_.name;
  for (const PropertyEntry& e : cfg.properties) {
    if (own.find(e.name)) continue;
    std::vector<std::string> paths;
    auto add = [&paths](std::string path) {
      if (std::find(paths.begin(), paths.end(), path) == paths.end()) paths.push_back(path);
    };
    for (VariantActivity* a : target_.activities) {
      if (a->properties().find(e.name)) add(component + "." + a->name() + "." + e.name);
      for (FunctionalitySlot* f : a->functionalities()) {
        // The plugin the cfg names, made but not set up (its constructor registers its
        // properties): this runs only on the way to an error.
        auto raw = runtime_ ? runtime_->plugins().createRaw(slotConfig(cfg, *a, *f).plugin,
                                                            f->interfaceName())
                            : Expected<std::shared_ptr<void>>(Status::Failure("no runtime"));
        if (raw && f->as(raw.value())->properties().find(e.name))
          add(component + "." + f->name() + "." + e.name);
      }
    }
    std::string text;
    for (const std::string& p : paths) text += (text.empty() ? "" : " or ") + p;
    return text.empty() ? std::string() : "; did you mean " + text + "?";
  }
  return std::string();
}

Status Configurator::applyEntries(const ComponentConfig& cfg) {
  const std::string& name = target_.name;
  const std::vector<VariantActivity*>& activities = target_.activities;
  PropertySet& properties = target_.properties;
  if (Status s = applyProperties(properties, cfg.properties, "component '" + name + "'"); !s)
    return Status::Failure(s.message() + propertyElsewhere(cfg));
  if (Status s = checkRequired(properties, "component '" + name + "'", cfg.source); !s) return s;

  for (const ActivityEntry& ae : cfg.activities) {
    VariantActivity* a = findActivity(activities, ae.name);
    if (!a) {
      std::string known;
      for (VariantActivity* x : activities) known += (known.empty() ? "" : ", ") + x->name();
      return Status::Failure(ae.source.text() + ": unknown activity '" + ae.name +
                             "' in component '" + name + "' (it has: " + known + ")");
    }
    const std::string owner = "activity '" + a->path() + "'";
    if (Status s = applyProperties(a->properties(), ae.properties, owner); !s) return s;
    if (Status s = bindPorts(*a, ae.publishers, false, owner); !s) return s;
    if (Status s = bindPorts(*a, ae.subscribers, true, owner); !s) return s;
    for (const FunctionalityEntry& fe : ae.functionalities)
      if (!a->findFunctionality(fe.name))
        return Status::Failure(fe.source.text() + ": " + owner + " has no functionality '" +
                               fe.name + "'");
  }
  for (VariantActivity* a : activities) {
    const ActivityEntry* entry = findActivityEntry(cfg, a->name());
    const Source& where = entry ? entry->source : cfg.source;
    if (Status s = checkRequired(a->properties(), "activity '" + a->path() + "'", where); !s)
      return s;
  }
  return Status::Ok();
}

// A plugin object for `slot`, its properties applied from `entries` (in order) and set up.
Expected<std::shared_ptr<void>> Configurator::make(
    FunctionalitySlot& slot, const std::string& plugin, const Source& pluginSource,
    const std::vector<const FunctionalityEntry*>& entries) {
  const std::string where = target_.name + "." + slot.name();
  auto raw = runtime_->plugins().createRaw(plugin, slot.interfaceName());
  if (!raw)
    return Status::Failure(pluginSource.text() + ": functionality " + where + ": " + raw.message());
  std::vector<PropertyEntry> properties;
  for (const FunctionalityEntry* fe : entries)
    properties.insert(properties.end(), fe->properties.begin(), fe->properties.end());
  if (Status s = setUp(*slot.as(raw.value()), properties,
                       FunctionalityContext{&runtime_->clock(), makeLogger(where), where},
                       "functionality " + where + " (plugin " + plugin + ")", pluginSource);
      !s)
    return s;
  return raw.value();
}

Status Configurator::makeFunctionalities(const ComponentConfig& cfg) {
  for (VariantActivity* a : target_.activities) {
    for (FunctionalitySlot* slot : a->functionalities()) {
      const SlotConfig sc = slotConfig(cfg, *a, *slot);
      auto made = make(*slot, sc.plugin, sc.pluginSource, sc.entries);
      if (!made) return made.status();
      slot->setPlugin(sc.plugin);
      slot->setInputs(inputsOf(*slot->as(made.value())));
      slot->assign(made.value());
    }
  }
  return Status::Ok();
}

Status Configurator::connectPorts(const ComponentConfig& cfg) {
  Runtime& runtime = *runtime_;
  for (VariantActivity* a : target_.activities) {
    for (PortBase* p : a->ports()) {
      p->setPath(a->path() + "." + p->name());
      const Expected<Transport*> found = runtime.transport(p->transport());
      if (!found)
        return Status::Failure(whereBound(cfg, *a, *p) + ": port '" + p->path() +
                               "': unknown transport '" + p->transport() + "' (" +
                               found.error().message() + ")");
      Transport* t = *found;
      // Samples from another process come in real time, while a simulated clock jumps ahead
      // whenever every thread of this process waits: it would race through its periods (a
      // core kept busy) and every timeout would fire at once.
      if (t != &runtime.inProcess() && !runtime.clock().isRealTime())
        return Status::Failure(whereBound(cfg, *a, *p) + ": port '" + p->path() + "': transport '" +
                               p->transport() + "' needs the realtime clock, not the " +
                               runtime.clock().name() + " one");
      // A publisher always delivers in process too; another transport adds a way out.
      const bool alsoInProcess =
          p->direction() == PortBase::Direction::Publisher && t != &runtime.inProcess();
      if (alsoInProcess)
        if (Status s = runtime.inProcess().connect(*p); !s) return s;
      if (Status s = t->connect(*p); !s) {
        if (alsoInProcess) runtime.inProcess().disconnect(*p);
        return s;
      }
      connected_.push_back(p);
    }
  }
  return Status::Ok();
}

void Configurator::release() {
  if (runtime_)
    for (PortBase* p : connected_) {
      // Found when it was connected; a transport, once loaded, stays.
      Transport* t = runtime_->transport(p->transport()).value_or(nullptr);
      if (t) t->disconnect(*p);
      if (t != &runtime_->inProcess() && p->direction() == PortBase::Direction::Publisher)
        runtime_->inProcess().disconnect(*p);
    }
  connected_.clear();
  for (VariantActivity* a : target_.activities)
    for (FunctionalitySlot* f : a->functionalities()) f->reset();
  applied_ = ComponentConfig{};
  runtime_ = nullptr;
}

Expected<Configurator::Offered> Configurator::offerSwap(const FunctionalityEntry& entry,
                                                        const std::string& activity) {
  // Every slot of that name gets its own object, all set up before any is offered: a plugin
  // that does not load or set up changes nothing.
  struct Made {
    FunctionalitySlot* slot;
    std::string plugin;
    std::shared_ptr<void> raw;
  };
  std::vector<Made> made;
  for (VariantActivity* a : target_.activities) {
    if (!activity.empty() && a->name() != activity) continue;
    FunctionalitySlot* slot = a->findFunctionality(entry.name);
    if (!slot) continue;
    const std::string plugin = entry.plugin.empty() ? slot->plugin() : entry.plugin;
    auto raw = make(*slot, plugin, entry.source, {&entry});
    if (!raw) {
      for (Made& m : made) m.slot->as(m.raw)->cleanupHook();
      return raw.status();
    }
    made.push_back({slot, plugin, raw.value()});
  }
  if (made.empty())
    return Status::Failure(entry.source.text() + ": component '" + target_.name +
                           "' has no functionality '" + entry.name + "'");
  for (Made& m : made) {
    m.slot->setInputs(inputsOf(*m.slot->as(m.raw)));
    m.slot->offer(std::move(m.raw), m.plugin);
  }
  return Offered{made.front().plugin, made.size()};
}

Status Configurator::reload(
    const ComponentConfig& cfg, const std::vector<Override>& overrides,
    const std::function<bool(const std::string&)>& swappable,
    const std::function<Status(const FunctionalityEntry&, const std::string&)>& swap,
    std::vector<std::string>& needRestart) {
  if (Status s = checkCfgName(cfg, target_.name); !s) return s;
  auto next = withOverrides(cfg, overrides, target_.name, target_.activities);
  if (!next) return next.status();
  const ReloadPlan plan =
      planReload(applied_, next.value(), target_.name, target_.activities, swappable);
  for (const ReloadPlan::Swap& s : plan.swaps)
    if (Status done = swap(s.entry, s.activity); !done) return done;
  needRestart.insert(needRestart.end(), plan.needRestart.begin(), plan.needRestart.end());
  // If a functionality could not be swapped, all keep their old record, and the next reload
  // swaps the others again (to the same) and reports it again.
  if (plan.complete) recordReload(applied_, next.value());
  return Status::Ok();
}

}  // namespace star::detail

namespace star {

Status applyProperties(PropertySet& set, const std::vector<PropertyEntry>& entries,
                       const std::string& owner) {
  for (const PropertyEntry& e : entries) {
    PropertyBase* p = set.find(e.name);
    if (!p)
      return Status::Failure(e.source.text() + ": unknown property '" + e.name + "' of " + owner +
                             " (known: " + set.names() + ")");
    if (Status s = p->setFromText(e.value); !s)
      return Status::Failure(e.source.text() + ": property '" + e.name + "' of " + owner + " (" +
                             p->typeName() + (p->unit().empty() ? "" : ", " + p->unit()) +
                             "): " + s.message());
  }
  return Status::Ok();
}

}  // namespace star
