#include "star/Deployment.hpp"

#include <nlohmann/json.hpp>

#include "config/ConfigXml.hpp"

namespace star {

Expected<DeploymentSpec> parseDeployment(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (Status s = loadXmlFile(doc, path, "deployment file"); !s) return s;
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "deployment")
    return Status::Failure(path + ": root element must be <deployment>");
  DeploymentSpec spec;
  spec.file = path;
  spec.name = root->Attribute("name") ? root->Attribute("name") : path;
  for (const tinyxml2::XMLElement* c = root->FirstChildElement(); c; c = c->NextSiblingElement()) {
    const std::string at = path + ":" + std::to_string(c->GetLineNum()) + ": ";
    if (std::string(c->Name()) == "transport") {
      auto t = detail::parseTransportElement(*c, path);
      if (!t) return t.status();
      for (const auto& other : spec.transports)
        if (other.name == t->name)
          return Status::Failure(at + "transport '" + t->name + "' is configured twice");
      spec.transports.push_back(std::move(t.value()));
      continue;
    }
    if (std::string(c->Name()) != "component")
      return Status::Failure(at + "unknown element <" + c->Name() +
                             ">, expected <component> or <transport>");
    if (Status s =
            checkXmlAttributes(path, c, {"name", "library", "cfg"}, {"name", "library", "cfg"});
        !s)
      return s;
    DeploymentSpec::Entry e{c->Attribute("name"),
                            c->Attribute("library"),
                            c->Attribute("cfg"),
                            Source{path, c->GetLineNum()},
                            {}};
    auto layer = detail::parseComponentElement(*c, path);
    if (!layer) return layer.status();
    e.layer = std::move(layer.value());
    for (const auto& other : spec.components)
      if (other.name == e.name)
        return Status::Failure(at + "component '" + e.name + "' is deployed twice");
    spec.components.push_back(std::move(e));
  }
  if (spec.components.empty()) return Status::Failure(path + ": deploys no component");
  return spec;
}

Expected<ComponentConfig> componentConfig(const DeploymentSpec& spec,
                                          const DeploymentSpec::Entry& entry) {
  auto path = findConfigFile(entry.cfg, foldersAround(spec.file));
  if (!path)
    return Status::Failure(entry.source.text() + ": cfg of '" + entry.name +
                           "': " + path.message());
  auto cfg = parseComponentConfig(path.value());
  if (!cfg) return cfg.status();
  mergeConfig(cfg.value(), entry.layer);
  return cfg;
}

Deployment::Deployment(Runtime& runtime) : runtime_(runtime) {}

Deployment::~Deployment() {
  stop();
  // A component in Error returns to Configured first; one whose thread hung is left as it is
  // (cleanup refuses it), since that thread may still use what cleanup would release.
  for (auto& c : components_) {
    if (c->state() == State::Error) c->recover();
    c->cleanup();
  }
}

Status Deployment::load(const DeploymentSpec& spec, const std::vector<Override>& overrides) {
  std::lock_guard<std::mutex> lock(mutex_);
  spec_ = spec;
  overrides_ = overrides;
  for (const Override& o : overrides) {
    bool known = false;
    for (const auto& e : spec.components) known = known || e.name == o.component;
    if (!known)
      return Status::Failure("--set " + o.text + ": deployment '" + spec.name +
                             "' has no component '" + o.component + "'");
  }
  if (Status s = runtime_.configureTransports(spec.name, spec.transports); !s) return s;
  for (const auto& e : spec.components) {
    // A stop asked for meanwhile (a signal) ends the configuration between two components.
    if (const auto stop = runtime_.outcome(); stop) break;
    auto fail = [&](const std::string& why) {
      for (auto& c : components_) c->cleanup();
      components_.clear();
      return Status::Failure(why);
    };
    auto component = runtime_.plugins().create<StarComponent>(e.library);
    if (!component)
      return fail(e.source.text() + ": component '" + e.name + "': " + component.message());
    auto cfg = componentConfig(spec, e);
    if (!cfg) return fail(cfg.message());
    component.value()->setName(e.name);
    if (Status s = component.value()->configure(cfg.value(), overrides, runtime_); !s)
      return fail(s.message());
    logger_->info("configured {} ({}) from {}{}", e.name, e.library, cfg.value().source.file,
                  e.layer.empty() ? "" : " with the changes at " + e.source.text());
    components_.push_back(component.value());
  }
  return Status::Ok();
}

Status Deployment::start() {
  // Every subscriber of every component listens before any thread runs, and a simulated
  // clock stands still until all threads exist: nothing published at start is lost.
  for (auto& c : components_)
    if (Status s = c->prepareStart(); !s) {
      stop();
      return s;
    }
  runtime_.clock().attach();
  Status result = Status::Ok();
  for (auto& c : components_) {
    result = c->launch();
    if (!result) break;
    logger_->info("started {}", c->name());
  }
  runtime_.clock().detach();
  if (!result) stop();
  return result;
}

Status Deployment::reload(std::vector<std::string>& needRestart) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto spec = parseDeployment(spec_.file);
  if (!spec) return spec.status();
  auto describe = [](const DeploymentSpec& d) {
    std::string out;
    for (const auto& e : d.components) out += e.name + "(" + e.library + ", " + e.cfg + ") ";
    return out;
  };
  if (describe(spec.value()) != describe(spec_))
    return Status::Failure(spec_.file +
                           ": its components, libraries or cfg files changed; that needs a "
                           "restart (nothing was changed)");
  // A transport's properties are taken once, before its first port.
  auto transports = [](const DeploymentSpec& d) {
    std::string out;
    for (const auto& t : d.transports)
      for (const auto& p : t.properties) out += t.name + "." + p.name + "=" + p.value + " ";
    return out;
  };
  if (transports(spec.value()) != transports(spec_))
    return Status::Failure(spec_.file +
                           ": its transports' properties changed; that needs a restart (nothing "
                           "was changed)");
  for (size_t i = 0; i < spec->components.size(); ++i) {
    auto cfg = componentConfig(spec.value(), spec->components[i]);
    if (!cfg) return cfg.status();
    if (Status s = components_[i]->reconfigure(cfg.value(), overrides_, needRestart); !s) return s;
  }
  spec_ = spec.value();
  return Status::Ok();
}

Status Deployment::stop(std::chrono::milliseconds bound) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string problems;
  // Reverse order: consumers of a component's output stop before it.
  for (auto it = components_.rbegin(); it != components_.rend(); ++it) {
    const State before = (*it)->state();
    if (before != State::Running && before != State::Error) continue;
    if (Status s = (*it)->stop(bound); !s) problems += (problems.empty() ? "" : "; ") + s.message();
    logger_->info("stopped {}", (*it)->name());
  }
  return problems.empty() ? Status::Ok() : Status::Failure(problems);
}

namespace {
std::string describe(const DeploymentOutcome& o) {
  using Kind = DeploymentOutcome::Kind;
  switch (o.kind) {
    case Kind::Done:
      if (o.success) return o.message.empty() ? o.who + " reports the deployment done" : o.message;
      return o.who + ": " + (o.message.empty() ? "finished unsuccessfully" : o.message);
    case Kind::Failed:
    case Kind::Timeout:
      return o.who + ": " + o.message;
    case Kind::StopRequested:
      return "stopped by " + o.message;
  }
  return o.message;
}
}  // namespace

std::string Deployment::resultLine(const DeploymentOutcome& outcome, const Status& stopped) {
  std::lock_guard<std::mutex> lock(mutex_);
  nlohmann::json fields = nlohmann::json::object();
  std::string hung;
  for (auto& c : components_) {
    if (c->threadsActive()) {  // its thread may still write what the hook would read
      hung += (hung.empty() ? "" : ", ") + c->name();
      continue;
    }
    try {
      c->addResultFields(fields);
    } catch (const std::exception& e) {
      logger_->error("{}: adding its result fields failed: {}", c->name(), e.what());
    }
    if (!fields.is_object()) {
      logger_->error("{}: its result fields are not a JSON object; dropped", c->name());
      fields = nlohmann::json::object();
    }
  }
  nlohmann::ordered_json line;
  line["result"] = stopped ? resultName(outcome) : "timeout";
  std::string reason = describe(outcome);
  if (!stopped)
    reason = "stopping timed out: " + stopped.message() + " (the run had ended: " + reason + ")";
  if (!hung.empty()) reason += " (no result fields from " + hung + ": a thread still runs)";
  line["reason"] = reason;
  for (auto it = fields.begin(); it != fields.end(); ++it)
    if (it.key() != "result" && it.key() != "reason")
      line[it.key()] = nlohmann::ordered_json::parse(
          it.value().dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  // Bytes that are not UTF-8 (a reason quoting a file) are replaced, never thrown on.
  return line.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

StarComponent* Deployment::find(const std::string& name) const {
  for (const auto& c : components_)
    if (c->name() == name) return c.get();
  return nullptr;
}

}  // namespace star
