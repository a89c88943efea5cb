#include "star/Component.hpp"

#include <vector>

#include "config/Configurator.hpp"

namespace star {

namespace {

// The lifecycle's guards in one place: the states each step may start from.
enum class Step { Configure, Start, Recover, Cleanup, Reconfigure };

const char* nameOf(Step step) {
  switch (step) {
    case Step::Configure:
      return "configure";
    case Step::Start:
      return "start";
    case Step::Recover:
      return "recover";
    case Step::Cleanup:
      return "clean up";
    case Step::Reconfigure:
      return "reconfigure or swap a functionality";
  }
  return "?";
}

std::vector<State> allowedFrom(Step step) {
  switch (step) {
    case Step::Configure:
      return {State::Created};
    case Step::Start:
      return {State::Configured, State::Stopped};
    case Step::Recover:
      return {State::Error};
    case Step::Cleanup:
      return {State::Configured, State::Stopped};
    case Step::Reconfigure:
      return {State::Configured, State::Running, State::Stopped, State::Error};
  }
  return {};
}

// "C: cannot start from state Running (only from Configured or Stopped)".
Status guard(Step step, State now, const std::string& component) {
  std::string from;
  for (State s : allowedFrom(step)) {
    if (s == now) return Status::Ok();
    from += std::string(from.empty() ? "" : " or ") + toString(s);
  }
  std::string hint;
  if (now == State::Running) hint = "; stop it first";
  if (now == State::Error && step != Step::Reconfigure) hint = "; recover it first";
  return Status::Failure(component + ": cannot " + nameOf(step) + " from state " + toString(now) +
                         " (only from " + from + ")" + hint);
}

}  // namespace

StarComponent::StarComponent()
    : configurator_(std::make_unique<detail::Configurator>(
          detail::ConfigTarget{name_, properties_, activities_})) {}

StarComponent::~StarComponent() = default;

Status StarComponent::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_.empty() ? Status::Ok() : Status::Failure(error_);
}

VariantActivity* StarComponent::findActivity(const std::string& name) const {
  for (VariantActivity* a : activities_)
    if (a->name() == name) return a;
  return nullptr;
}

Status StarComponent::configure(const ComponentConfig& cfg, const std::vector<Override>& overrides,
                                Runtime& runtime) {
  if (Status s = guard(Step::Configure, state_.load(), name_); !s) return s;
  if (name_.empty()) name_ = cfg.name;
  logger_ = makeLogger(name_);
  runtime_ = &runtime;
  Status s = configurator_->apply(cfg, overrides, runtime);
  for (VariantActivity* a : activities_)
    if (s) s = a->configure(runtime);
  if (s) s = configureHook().prefixed(name_);
  if (!s) {
    release();
    return s;
  }
  state_.store(State::Configured);
  logger_->debug("configured from {}", cfg.source.file);
  return Status::Ok();
}

Status StarComponent::reconfigure(const ComponentConfig& cfg,
                                  const std::vector<Override>& overrides,
                                  std::vector<std::string>& needRestart) {
  if (Status s = guard(Step::Reconfigure, state_.load(), name_); !s) return s;
  return configurator_->reload(
      cfg, overrides, [this](const std::string& slot) { return swappableAtRunTime(slot); },
      [this](const FunctionalityEntry& entry, const std::string& activity) {
        return swapFunctionality(entry, activity);
      },
      needRestart);
}

Status StarComponent::swapFunctionality(const FunctionalityEntry& entry,
                                        const std::string& activity) {
  if (Status s = guard(Step::Reconfigure, state_.load(), name_); !s) return s;
  const std::string where = name_ + "." + entry.name;
  if (!swappableAtRunTime(entry.name))
    return Status::Failure(where + " is not swapped at run time: restart the component");
  auto offered = configurator_->offerSwap(entry, activity);
  if (!offered) return offered.status();
  // An activity whose thread does not run takes it now; a running one before its next updateHook()
  // or callback (one that stopped, when it starts again).
  for (VariantActivity* a : activities_)
    if (!a->threadActive()) a->installPendingFunctionalities();
  logger_->info("functionality {}: plugin {} offered to {} activities", where, offered->plugin,
                offered->slots);
  return Status::Ok();
}

Status StarComponent::start() {
  Status s = prepareStart();
  return s ? launch() : s;
}

Status StarComponent::prepareStart() {
  if (Status s = guard(Step::Start, state_.load(), name_); !s) return s;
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
    if (Status s = a->join(bound); !s) hung += (hung.empty() ? "" : "; ") + s.message();
  State expected = State::Running;
  state_.compare_exchange_strong(expected, State::Stopped);
  if (!hung.empty()) {
    logger_->error("stop: {}", hung);
    return Status::Failure(hung);
  }
  return Status::Ok();
}

Status StarComponent::recover() {
  if (Status s = guard(Step::Recover, state_.load(), name_); !s) return s;
  stop();
  for (VariantActivity* a : activities_)
    if (Status s = a->recover(); !s) return s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    error_.clear();
  }
  state_.store(State::Configured);
  return Status::Ok();
}

Status StarComponent::cleanup() {
  const State now = state_.load();
  if (now == State::Created) return Status::Ok();  // nothing was configured, or already undone
  if (Status s = guard(Step::Cleanup, now, name_); !s) return s;
  // Stopped, yet a thread that did not finish within stop's bound may still use what would be
  // released here.
  if (threadsActive())
    return Status::Failure(name_ + ": cannot clean up while a thread still runs (it hung)");
  release();
  return Status::Ok();
}

void StarComponent::release() {
  configurator_->release();
  for (VariantActivity* a : activities_) a->cleanup();
  state_.store(State::Created);
}

void StarComponent::activityFailed(VariantActivity& activity, const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_.empty()) error_ = activity.path() + ": " + reason;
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
