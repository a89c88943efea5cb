#include "star/Component.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace star {

namespace {

// `where` is the element the property belongs in (the component's, the activity's or the
// functionality's), so that the error points at where to add it.
Status checkRequired(const PropertySet& set, const std::string& owner, const Source& where) {
  for (const PropertyBase* p : set.all())
    if (p->required() && !p->isSet())
      return Status::Failure(where.text() + ": required property '" + p->name() + "' of " + owner +
                             " is not set (" + p->doc() + ")");
  return Status::Ok();
}

// What a file holds now (its whole text: input files are small cfg files), or a mark that it
// cannot be read.
std::string fingerprint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "\x01unreadable";
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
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

}  // namespace

std::string StarComponent::errorReason() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return errorReason_;
}

VariantActivity* StarComponent::findActivity(const std::string& name) const {
  for (VariantActivity* a : activities_)
    if (a->name() == name) return a;
  return nullptr;
}

Status StarComponent::configure(const ComponentConfig& cfgIn,
                                const std::vector<Override>& overrides, Runtime& runtime) {
  if (state_.load() != State::Created)
    return Status::Failure(name_ + ": configure needs state Created, not " +
                           toString(state_.load()));
  if (name_.empty()) name_ = cfgIn.name;
  logger_ = makeLogger(name_);
  runtime_ = &runtime;
  const std::string file = cfgIn.source.file;
  if (cfgIn.name != name_)
    return Status::Failure(cfgIn.source.text() + ": cfg is for component '" + cfgIn.name +
                           "', but it is deployed as '" + name_ + "'");

  auto withSets = withOverrides(cfgIn, overrides);
  if (!withSets) return withSets.status();
  const ComponentConfig& cfg = withSets.value();

  for (PropertyBase* p : properties_.all()) p->resetToDefault();
  for (VariantActivity* a : activities_)
    for (PropertyBase* p : a->properties().all()) p->resetToDefault();

  Status s = applyConfig(cfg, runtime);
  if (s) s = loadFunctionalities(cfg, runtime);
  if (s) s = connectPorts(cfg, runtime);
  for (VariantActivity* a : activities_)
    if (s) s = a->configure(runtime);
  if (s) s = configureHook().prefixed(name_);
  if (!s) {
    cleanup();
    return s;
  }
  state_.store(State::Configured);
  effective_ = cfg;
  logger_->debug("configured from {}", file);
  return Status::Ok();
}

// Overrides become cfg entries, so that they pass exactly the same checks.
Expected<ComponentConfig> StarComponent::withOverrides(
    const ComponentConfig& cfgIn, const std::vector<Override>& overrides) const {
  ComponentConfig cfg = cfgIn;
  for (const Override& o : overrides) {
    if (o.component != name_) continue;
    const Source src{"--set " + o.text, 0};
    if (o.path.size() == 1) {
      upsertProperty(cfg.properties, PropertyEntry{o.path[0], o.value, src});
      continue;
    }
    const std::string& owner = o.path[0];
    if (findActivity(owner)) {
      auto it = std::find_if(cfg.activities.begin(), cfg.activities.end(),
                             [&](const ActivityEntry& a) { return a.name == owner; });
      if (it == cfg.activities.end()) {
        cfg.activities.push_back(ActivityEntry{owner, src, {}, {}, {}, {}});
        it = cfg.activities.end() - 1;
      }
      upsertProperty(it->properties, PropertyEntry{o.path[1], o.value, src});
      continue;
    }
    bool isSlot = false;
    for (VariantActivity* a : activities_) isSlot = isSlot || a->findFunctionality(owner);
    if (!isSlot) {
      std::string known;
      for (VariantActivity* a : activities_) {
        known += (known.empty() ? "" : ", ") + a->name();
        for (FunctionalitySlot* f : a->functionalities()) known += ", " + f->name();
      }
      return Status::Failure(src.text() + ": component '" + name_ +
                             "' has no activity or functionality '" + owner +
                             "' (it has: " + known + ")");
    }
    auto it = std::find_if(cfg.functionalities.begin(), cfg.functionalities.end(),
                           [&](const FunctionalityEntry& f) { return f.name == owner; });
    if (it == cfg.functionalities.end()) {
      cfg.functionalities.push_back(FunctionalityEntry{owner, "", src, {}});
      it = cfg.functionalities.end() - 1;
    }
    upsertProperty(it->properties, PropertyEntry{o.path[1], o.value, src});
  }

  return cfg;
}

Status StarComponent::applyConfig(const ComponentConfig& cfg, Runtime& /*runtime*/) {
  if (Status s = applyProperties(properties_, cfg.properties, "component '" + name_ + "'"); !s)
    return s;
  if (Status s = checkRequired(properties_, "component '" + name_ + "'", cfg.source); !s) return s;

  for (const ActivityEntry& ae : cfg.activities) {
    VariantActivity* a = findActivity(ae.name);
    if (!a) {
      std::string known;
      for (VariantActivity* x : activities_) known += (known.empty() ? "" : ", ") + x->name();
      return Status::Failure(ae.source.text() + ": unknown activity '" + ae.name +
                             "' in component '" + name_ + "' (it has: " + known + ")");
    }
    const std::string owner = "activity '" + a->path() + "'";
    if (Status s = applyProperties(a->properties(), ae.properties, owner); !s) return s;
    for (const auto* list : {&ae.publishers, &ae.subscribers}) {
      const bool sub = list == &ae.subscribers;
      for (const PortEntry& pe : *list) {
        PortBase* port = a->findPort(
            pe.name, sub ? PortBase::Direction::Subscriber : PortBase::Direction::Publisher);
        if (!port)
          return Status::Failure(pe.source.text() + ": " + owner + " has no " +
                                 (sub ? "subscriber" : "publisher") + " '" + pe.name + "'");
        port->bind(pe.topic.empty() ? port->topic() : pe.topic,
                   pe.transport.empty() ? port->transport() : pe.transport);
        if (!pe.semantics.empty()) {
          auto sem = Semantics::parse(pe.semantics);
          if (!sem)
            return Status::Failure(pe.source.text() + ": subscriber '" + pe.name +
                                   "': " + sem.reason());
          static_cast<SubscriberBase*>(port)->setSemantics(sem.value());
        }
        if (!pe.initial.empty()) {
          auto initial = parseInitial(pe.initial);
          if (!initial)
            return Status::Failure(pe.source.text() + ": subscriber '" + pe.name +
                                   "': " + initial.reason());
          static_cast<SubscriberBase*>(port)->setInitial(initial.value());
        }
      }
    }
    for (const FunctionalityEntry& fe : ae.functionalities)
      if (!a->findFunctionality(fe.name))
        return Status::Failure(fe.source.text() + ": " + owner + " has no functionality '" +
                               fe.name + "'");
  }
  for (VariantActivity* a : activities_) {
    const auto entry = std::find_if(cfg.activities.begin(), cfg.activities.end(),
                                    [&](const ActivityEntry& e) { return e.name == a->name(); });
    const Source& where = entry != cfg.activities.end() ? entry->source : cfg.source;
    if (Status s = checkRequired(a->properties(), "activity '" + a->path() + "'", where); !s)
      return s;
  }
  return Status::Ok();
}

namespace {
// A plugin object for `slot`, its properties applied from `entries` (in order) and set up.
Expected<std::shared_ptr<void>> makeFunctionality(
    FunctionalitySlot& slot, const std::string& plugin, const Source& pluginSource,
    const std::vector<const FunctionalityEntry*>& entries, Runtime& runtime,
    const std::string& where) {
  auto raw = runtime.plugins().createRaw(plugin, slot.interfaceName());
  if (!raw)
    return Status::Failure(pluginSource.text() + ": functionality " + where + ": " + raw.reason());
  Functionality* f = slot.as(raw.value());
  const std::string owner = "functionality " + where + " (plugin " + plugin + ")";
  for (const FunctionalityEntry* fe : entries)
    if (Status s = applyProperties(f->properties(), fe->properties, owner); !s) return s;
  if (Status s = checkRequired(f->properties(), owner, pluginSource); !s) return s;
  FunctionalityContext ctx{&runtime.clock(), makeLogger(where), where};
  Status s = Status::Ok();
  try {
    s = f->start(std::move(ctx));
  } catch (const std::exception& e) {
    s = Status::Failure(std::string("threw: ") + e.what());
  }
  if (!s) return Status::Failure(owner + ": setup failed: " + s.reason());
  return raw.value();
}
}  // namespace

namespace {
// What the cfg says for one activity's slot: the plugin, where that was said, and the entries
// whose properties apply, in order: the activity's own first, then component-level ones, which
// hold the --set overrides and so must come last.
struct SlotConfig {
  std::string plugin;
  Source pluginSource;
  std::vector<const FunctionalityEntry*> entries;
};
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
// The properties a list of entries ends up setting, by name (later entries win), sorted.
std::vector<PropertyEntry> merged(const std::vector<PropertyEntry>& entries) {
  std::vector<PropertyEntry> out;
  for (const PropertyEntry& p : entries) upsertProperty(out, p);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}
std::vector<PropertyEntry> merged(const std::vector<const FunctionalityEntry*>& entries) {
  std::vector<PropertyEntry> all;
  for (const FunctionalityEntry* fe : entries)
    all.insert(all.end(), fe->properties.begin(), fe->properties.end());
  return merged(all);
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
const ActivityEntry* findEntry(const ComponentConfig& cfg, const std::string& activity) {
  for (const ActivityEntry& ae : cfg.activities)
    if (ae.name == activity) return &ae;
  return nullptr;
}
}  // namespace

Status StarComponent::loadFunctionalities(const ComponentConfig& cfg, Runtime& runtime) {
  for (VariantActivity* a : activities_) {
    for (FunctionalitySlot* slot : a->functionalities()) {
      const SlotConfig sc = slotConfig(cfg, *a, *slot);
      auto made = makeFunctionality(*slot, sc.plugin, sc.pluginSource, sc.entries, runtime,
                                    name_ + "." + slot->name());
      if (!made) return made.status();
      slot->setPlugin(sc.plugin);
      slot->setInputs(inputsOf(*slot->as(made.value())));
      slot->assign(made.value());
    }
  }
  return Status::Ok();
}

Status StarComponent::reconfigure(const ComponentConfig& cfgIn,
                                  const std::vector<Override>& overrides,
                                  std::vector<std::string>& needRestart) {
  if (state_.load() == State::Created || !runtime_)
    return Status::Failure(name_ + ": reconfigure needs a configured component");
  if (cfgIn.name != name_)
    return Status::Failure(cfgIn.source.text() + ": cfg is for component '" + cfgIn.name +
                           "', but it is deployed as '" + name_ + "'");
  auto next = withOverrides(cfgIn, overrides);
  if (!next) return next.status();
  // Functionalities: swapped where their plugin or properties changed.
  bool allSwapped = true;
  for (VariantActivity* a : activities_) {
    for (FunctionalitySlot* slot : a->functionalities()) {
      const SlotConfig before = slotConfig(effective_, *a, *slot);
      const SlotConfig after = slotConfig(next.value(), *a, *slot);
      const std::vector<PropertyEntry> props = merged(after.entries);
      if (before.plugin == after.plugin && sameValues(merged(before.entries), props) &&
          !inputsChanged(*slot))
        continue;
      if (!swappableAtRunTime(slot->name())) {
        needRestart.push_back(a->path() + "." + slot->name() +
                              ": plugin or properties (not swapped at run time)");
        allSwapped = false;
        continue;
      }
      const FunctionalityEntry entry{slot->name(), after.plugin, after.pluginSource, props};
      if (Status s = swapFunctionality(entry, a->name()); !s) return s;
    }
  }
  // The rest is read at configure or start time only.
  if (!sameValues(merged(effective_.properties), merged(next->properties)))
    needRestart.push_back(name_ + ": component properties");
  for (VariantActivity* a : activities_) {
    const ActivityEntry* was = findEntry(effective_, a->name());
    const ActivityEntry* is = findEntry(next.value(), a->name());
    const ActivityEntry none{};
    const ActivityEntry& w = was ? *was : none;
    const ActivityEntry& i = is ? *is : none;
    if (!sameValues(merged(w.properties), merged(i.properties)))
      needRestart.push_back(a->path() + ": properties");
    if (!samePorts(w.publishers, i.publishers) || !samePorts(w.subscribers, i.subscribers))
      needRestart.push_back(a->path() + ": ports");
  }
  // What runs now: the new functionalities, the old rest (so that a later reload still says
  // what waits for a restart). If a functionality could not be swapped, all keep their old
  // record, and the next reload swaps the others again (to the same) and reports it again.
  if (!allSwapped) return Status::Ok();
  effective_.functionalities = next->functionalities;
  for (ActivityEntry& ae : effective_.activities) {
    const ActivityEntry* is = findEntry(next.value(), ae.name);
    ae.functionalities = is ? is->functionalities : std::vector<FunctionalityEntry>{};
  }
  for (const ActivityEntry& ae : next->activities)
    if (!findEntry(effective_, ae.name))
      effective_.activities.push_back(
          ActivityEntry{ae.name, ae.source, {}, {}, {}, ae.functionalities});
  return Status::Ok();
}

Status StarComponent::swapFunctionality(const FunctionalityEntry& entry,
                                        const std::string& activity) {
  const State st = state_.load();
  if (st == State::Created || !runtime_)
    return Status::Failure(name_ + ": cannot swap functionality '" + entry.name +
                           "' before the component is configured");
  const std::string where = name_ + "." + entry.name;
  if (!swappableAtRunTime(entry.name))
    return Status::Failure(where + " is not swapped at run time: restart the component");
  // Every slot of that name gets its own object, all set up before any is offered: a plugin
  // that does not load or set up changes nothing.
  struct Made {
    FunctionalitySlot* slot;
    std::string plugin;
    std::shared_ptr<void> raw;
  };
  std::vector<Made> made;
  for (VariantActivity* a : activities_) {
    if (!activity.empty() && a->name() != activity) continue;
    FunctionalitySlot* slot = a->findFunctionality(entry.name);
    if (!slot) continue;
    const std::string plugin = entry.plugin.empty() ? slot->plugin() : entry.plugin;
    auto raw = makeFunctionality(*slot, plugin, entry.source, {&entry}, *runtime_, where);
    if (!raw) {
      for (Made& m : made) m.slot->as(m.raw)->dismiss();
      return raw.status();
    }
    made.push_back({slot, plugin, raw.value()});
  }
  if (made.empty())
    return Status::Failure(entry.source.text() + ": component '" + name_ +
                           "' has no functionality '" + entry.name + "'");
  for (Made& m : made) {
    m.slot->setInputs(inputsOf(*m.slot->as(m.raw)));
    m.slot->offer(std::move(m.raw), m.plugin);
  }
  // An activity whose thread does not run takes it now; a running one before its next task()
  // or callback (one that stopped, when it starts again).
  for (VariantActivity* a : activities_)
    if (!a->threadActive()) a->installPendingFunctionalities();
  logger_->info("functionality {}: plugin {} offered to {} activities", where, made.front().plugin,
                made.size());
  return Status::Ok();
}

namespace {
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
}  // namespace

Status StarComponent::connectPorts(const ComponentConfig& cfg, Runtime& runtime) {
  for (VariantActivity* a : activities_) {
    for (PortBase* p : a->ports()) {
      p->setPath(a->path() + "." + p->name());
      std::string why;
      Transport* t = runtime.transport(p->transport(), &why);
      if (!t)
        return Status::Failure(whereBound(cfg, *a, *p) + ": port '" + p->path() +
                               "': unknown transport '" + p->transport() + "' (" + why + ")");
      // Samples from another process come in real time, while a simulated clock jumps ahead
      // whenever every thread of this process waits: it would race through its periods (a
      // core kept busy) and every timeout would fire at once.
      if (t != &runtime.inProcess() && !runtime.clock().isRealTime())
        return Status::Failure(whereBound(cfg, *a, *p) + ": port '" + p->path() + "': transport '" +
                               p->transport() +
                               "' needs the realtime clock, "
                               "not the " +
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

Status StarComponent::start() {
  Status s = prepareStart();
  return s ? launch() : s;
}

Status StarComponent::prepareStart() {
  const State st = state_.load();
  if (st != State::Configured && st != State::Stopped)
    return Status::Failure(name_ + ": cannot start from state " + toString(st));
  for (VariantActivity* a : activities_)
    if (Status s = a->prepareStart(); !s) return s;
  state_.store(State::Running);
  return Status::Ok();
}

Status StarComponent::launch() {
  // Hold a simulated clock until every activity has its thread (no-op in real time).
  if (runtime_) runtime_->clock().attach();
  Status result = Status::Ok();
  for (VariantActivity* a : activities_)
    if (result) result = a->launch();
  if (runtime_) runtime_->clock().detach();
  if (!result) stop();
  return result;
}

Status StarComponent::stop(std::chrono::milliseconds bound) {
  for (VariantActivity* a : activities_) a->requestStop();
  std::string hung;
  for (VariantActivity* a : activities_)
    if (Status s = a->join(bound); !s) hung += (hung.empty() ? "" : "; ") + s.reason();
  State expected = State::Running;
  state_.compare_exchange_strong(expected, State::Stopped);
  if (!hung.empty()) {
    logger_->error("stop: {}", hung);
    return Status::Failure(hung);
  }
  return Status::Ok();
}

Status StarComponent::recover() {
  if (state_.load() != State::Error)
    return Status::Failure(name_ + ": recover needs state Error, not " + toString(state_.load()));
  stop();
  for (VariantActivity* a : activities_)
    if (Status s = a->recover(); !s) return s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    errorReason_.clear();
  }
  state_.store(State::Configured);
  return Status::Ok();
}

void StarComponent::cleanup() {
  if (runtime_)
    for (PortBase* p : connected_) {
      Transport* t = runtime_->transport(p->transport());
      if (t) t->disconnect(*p);
      if (t != &runtime_->inProcess() && p->direction() == PortBase::Direction::Publisher)
        runtime_->inProcess().disconnect(*p);
    }
  connected_.clear();
  for (VariantActivity* a : activities_) a->cleanup();
  state_.store(State::Created);
}

void StarComponent::activityFailed(VariantActivity& activity, const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (errorReason_.empty()) errorReason_ = activity.path() + ": " + reason;
  }
  state_.store(State::Error);
  for (VariantActivity* a : activities_)
    if (a != &activity) a->requestStop();
  if (runtime_) runtime_->reportError(activity.path(), reason);
}

void StarComponent::deploymentDone(bool success, std::string reason) {
  if (runtime_) runtime_->reportDone(name_, success, std::move(reason));
}

void StarComponent::deploymentTimeout(std::string reason) {
  if (runtime_) runtime_->reportTimeout(name_, std::move(reason));
}

bool StarComponent::threadsActive() const {
  for (const VariantActivity* a : activities_)
    if (a->threadActive()) return true;
  return false;
}

}  // namespace star
