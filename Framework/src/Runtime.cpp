#include "star/Runtime.hpp"

namespace star {

Runtime::Runtime(Clock& clock, PluginLoader loader) : clock_(clock), loader_(std::move(loader)) {}

Expected<Transport*> Runtime::transport(const std::string& name) {
  if (name.empty() || name == inProcess_.name()) return &inProcess_;
  std::lock_guard<std::mutex> lock(transportsMutex_);
  for (auto& t : transports_)
    if (name == t->name()) return t.get();
  auto loaded = loader_.create<Transport>("star_transport_" + name);
  if (!loaded) return loaded.status();
  // Its properties from the deployment, if it names this transport; a transport that does not
  // configure is not kept, so that every port on it fails with the same reason.
  const std::string owner = "transport '" + name + "'";
  for (const TransportEntry& e : transportCfg_)
    if (e.name == name)
      if (Status s = applyProperties(loaded.value()->properties(), e.properties, owner); !s)
        return s;
  TransportContext context{deployment_,
                           [this, owner](const std::string& why) { reportError(owner, why); }};
  if (Status s = loaded.value()->configure(std::move(context)); !s) return s.prefixed(owner);
  transports_.push_back(loaded.value());
  return loaded.value().get();
}

Status Runtime::configureTransports(std::string deployment, std::vector<TransportEntry> entries) {
  {
    std::lock_guard<std::mutex> lock(transportsMutex_);
    deployment_ = std::move(deployment);
    transportCfg_ = entries;
  }
  for (const TransportEntry& e : entries) {
    if (e.name == inProcess_.name()) {  // built in, configured by none: it has no properties
      if (Status s =
              applyProperties(inProcess_.properties(), e.properties, "transport '" + e.name + "'");
          !s)
        return s;
      continue;
    }
    const Expected<Transport*> t = transport(e.name);
    if (t) continue;
    // A property's error already says where it is; a plugin that is missing does not.
    if (t.message().rfind(e.source.file, 0) == 0) return t.status();
    return Status::Failure(e.source.text() + ": transport '" + e.name + "': " + t.message());
  }
  return Status::Ok();
}

void Runtime::report(DeploymentOutcome o) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (outcome_) {
      logger_->debug("after the deployment's outcome, {} also reported: {}", o.who, o.message);
      return;
    }
    outcome_ = std::move(o);
  }
  // The run has ended: on the simulated clock nothing runs on until the runner stops it.
  clock_.hold();
  cv_.notify_all();
}

void Runtime::reportDone(const std::string& who, bool success, std::string result) {
  report({DeploymentOutcome::Kind::Done, success, who, std::move(result)});
}

void Runtime::reportError(const std::string& who, std::string reason) {
  report({DeploymentOutcome::Kind::Failed, false, who, std::move(reason)});
}

void Runtime::reportTimeout(const std::string& who, std::string reason) {
  report({DeploymentOutcome::Kind::Timeout, false, who, std::move(reason)});
}

const char* resultName(const DeploymentOutcome& o) {
  switch (o.kind) {
    case DeploymentOutcome::Kind::Done:
      return o.success ? "done" : "failed";
    case DeploymentOutcome::Kind::Failed:
      return "failed";
    case DeploymentOutcome::Kind::StopRequested:
      return "interrupted";
    case DeploymentOutcome::Kind::Timeout:
      return "timeout";
  }
  return "failed";
}

void Runtime::requestStop(std::string why) {
  report({DeploymentOutcome::Kind::StopRequested, false, "runner", std::move(why)});
}

DeploymentOutcome Runtime::waitForOutcome() {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return outcome_.has_value(); });
  return *outcome_;
}

std::optional<DeploymentOutcome> Runtime::outcome() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return outcome_;
}

}  // namespace star
