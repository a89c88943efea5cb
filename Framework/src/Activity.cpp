#include "star/Activity.hpp"

#include <exception>
#include <system_error>

#include <sys/prctl.h>  // Linux only, as the realtime clock (Clock.cpp)

#include "star/Component.hpp"
#include "star/Runtime.hpp"

namespace star {

const char* toString(State s) {
  switch (s) {
    case State::Created:
      return "Created";
    case State::Configured:
      return "Configured";
    case State::Running:
      return "Running";
    case State::Stopped:
      return "Stopped";
    case State::Error:
      return "Error";
  }
  return "?";
}

VariantActivity::VariantActivity(StarComponent& owner, std::string name)
    : owner_(owner), name_(std::move(name)) {
  owner_.addActivity(*this);
}

VariantActivity::~VariantActivity() {
  if (thread_.joinable()) {
    // The component should have been stopped; the derived part of this object is gone now,
    // so this is only a last line of defence against a leaked thread.
    requestStop();
    thread_.join();
  }
}

std::string VariantActivity::path() const { return owner_.name() + "." + name_; }

Status VariantActivity::error() const {
  std::lock_guard<std::mutex> lock(errorMutex_);
  return error_.empty() ? Status::Ok() : Status::Failure(error_);
}

PortBase* VariantActivity::findPort(const std::string& name, PortBase::Direction dir) const {
  for (PortBase* p : ports_)
    if (p->name() == name && p->direction() == dir) return p;
  return nullptr;
}

FunctionalitySlot* VariantActivity::findFunctionality(const std::string& name) const {
  for (FunctionalitySlot* f : functionalities_)
    if (f->name() == name) return f;
  return nullptr;
}

void VariantActivity::addSubscriber(SubscriberBase& s, Callback cb) {
  if (cb) throw std::logic_error("only a SporadicActivity runs callbacks per sample");
  ports_.push_back(&s);
}

bool VariantActivity::threadActive() const {
  std::lock_guard<std::mutex> lock(doneMutex_);
  return !done_;
}

void VariantActivity::installPendingFunctionalities() {
  for (FunctionalitySlot* f : functionalities_)
    if (f->installPending()) logger_->info("functionality {} is now {}", f->name(), f->plugin());
}

void VariantActivity::fail(std::string reason) {
  std::lock_guard<std::mutex> lock(errorMutex_);
  if (pendingFailure_.empty()) pendingFailure_ = std::move(reason);
  failurePending_.store(true);
}

void VariantActivity::setError(const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(errorMutex_);
    error_ = reason;
  }
  state_.store(State::Error);
  logger_->error("{}", reason);
  owner_.activityFailed(*this, reason);
}

bool VariantActivity::guard(const char* hook, const std::function<Status()>& f) {
  Status s = Status::Ok();
  try {
    s = f();
  } catch (const std::exception& e) {
    s = Status::Failure(std::string("threw: ") + e.what());
  } catch (...) {
    s = Status::Failure("threw a non-standard exception");
  }
  if (s && !failurePending_.load()) return true;
  std::string pending;
  {
    std::lock_guard<std::mutex> lock(errorMutex_);
    pending.swap(pendingFailure_);
    failurePending_.store(false);
  }
  if (s && pending.empty()) return true;
  setError(std::string(hook) + " failed: " + (s ? pending : s.message()));
  return false;
}

Status VariantActivity::configure(Runtime& runtime) {
  runtime_ = &runtime;
  clock_ = &runtime.clock();
  logger_ = makeLogger(path());
  for (PortBase* p : ports_) {
    p->setPath(path() + "." + p->name());
    if (auto* sub = dynamic_cast<SubscriberBase*>(p)) sub->setLogger(logger_);
  }
  Status s = Status::Ok();
  try {
    s = configureHook();
  } catch (const std::exception& e) {
    s = Status::Failure(std::string("threw: ") + e.what());
  }
  if (!s) return s.prefixed(path() + ": configureHook");
  state_.store(State::Configured);
  return Status::Ok();
}

Status VariantActivity::prepareStart() {
  const State st = state_.load();
  if (st != State::Configured && st != State::Stopped)
    return Status::Failure(path() + ": cannot start from state " + toString(st));
  if (thread_.joinable()) thread_.join();  // a finished previous run
  stop_.store(false);
  installPendingFunctionalities();  // offered while it did not run
  prepareRun();
  for (PortBase* p : ports_)
    if (auto* sub = dynamic_cast<SubscriberBase*>(p)) sub->setActive(true);
  return Status::Ok();
}

Status VariantActivity::launch() {
  if (thread_.joinable()) return Status::Failure(path() + ": already running");
  {
    std::lock_guard<std::mutex> lock(doneMutex_);
    done_ = false;
  }
  state_.store(State::Running);
  // Attach before the thread exists, so that a simulated clock cannot run ahead of it.
  clock_->attach();
  try {
    thread_ = std::thread([this] { threadMain(); });
  } catch (const std::system_error& e) {
    // Out of threads or memory (a ulimit): a failed start, so that the deployment stops what
    // already runs (an arm already connected is stopped and let go) and says why.
    clock_->detach();
    state_.store(State::Stopped);
    {
      std::lock_guard<std::mutex> lock(doneMutex_);
      done_ = true;
    }
    return Status::Failure(path() + ": cannot start its thread: " + e.what());
  }
  return Status::Ok();
}

void VariantActivity::threadMain() {
  if (guard("startHook", [this] { return startHook(); })) {
    run();
    guard("stopHook", [this] { return stopHook(); });
  }
  State expected = State::Running;
  state_.compare_exchange_strong(expected, State::Stopped);
  clock_->detach();
  {
    std::lock_guard<std::mutex> lock(doneMutex_);
    done_ = true;
  }
  doneCv_.notify_all();
}

void VariantActivity::requestStop() {
  stop_.store(true);
  for (PortBase* p : ports_)
    if (auto* sub = dynamic_cast<SubscriberBase*>(p)) sub->setActive(false);
  if (clock_) clock_->wake(slot_);
}

Status VariantActivity::join(std::chrono::milliseconds bound) {
  std::unique_lock<std::mutex> lock(doneMutex_);
  if (!doneCv_.wait_for(lock, bound, [this] { return done_; }))
    return Status::Failure(path() + ": thread did not finish within " +
                           std::to_string(bound.count()) + " ms (a hook is hanging)");
  lock.unlock();
  if (thread_.joinable()) thread_.join();
  return Status::Ok();
}

Status VariantActivity::recover() {
  if (state_.load() != State::Error) return Status::Ok();
  requestStop();
  if (Status s = join(std::chrono::milliseconds(2000)); !s) return s;
  {
    std::lock_guard<std::mutex> lock(errorMutex_);
    error_.clear();
    pendingFailure_.clear();
    failurePending_.store(false);
  }
  state_.store(State::Configured);
  return Status::Ok();
}

void VariantActivity::cleanup() { state_.store(State::Created); }

PeriodicActivity::PeriodicActivity(StarComponent& owner, std::string name,
                                   double defaultPeriodSeconds)
    : VariantActivity(owner, std::move(name)),
      period_("Period", defaultPeriodSeconds, "s", "time between two updateHook() calls",
              valid::inRange(1e-6, 3600.0)),
      overrunPolicy_("OverrunPolicy", "skip", "",
                     "after an overrun: 'skip' to the next future deadline, or 'catchup' to "
                     "run the missed cycles back to back",
                     valid::oneOf({"skip", "catchup"})) {
  registerProperty(period_, overrunPolicy_);
}

void PeriodicActivity::run() {
  // Linux lets a timed wait of a normal thread end up to 50 us late (the timer slack) to batch
  // wake-ups; a periodic activity wants its deadline, so this thread asks for none.
  if (clock().isRealTime()) prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  const Duration period = fromSeconds(period_.get());
  const bool skip = overrunPolicy_.get() == "skip";
  const std::function<bool()> stopping = [this] { return stopRequested(); };
  Time deadline = clock().now();
  while (!stopRequested()) {
    if (clock().waitUntil(slot_, deadline, stopping)) break;
    deadline_.store(deadline.count());
    installPendingFunctionalities();  // between two updateHook() calls, never during one
    const Cycle cycle{clock().now(), period};
    if (!guard("updateHook", [this, &cycle] { return updateHook(cycle); })) return;
    cycles_.fetch_add(1);
    deadline += period;
    const Time now = clock().now();
    if (now > deadline) {
      overruns_.fetch_add(1);
      const Duration late = now - deadline;
      if (!guard("overrunHook", [&] {
            overrunHook(late);
            return Status::Ok();
          }))
        return;
      if (skip) deadline += period * ((now - deadline) / period + 1);
    }
  }
}

SporadicActivity::SporadicActivity(StarComponent& owner, std::string name)
    : VariantActivity(owner, std::move(name)),
      spinWindow_("SpinWindow", 0.0, "s",
                  "after each callback, poll this long for the next sample before sleeping "
                  "(0: sleep at once); the thread keeps a core busy while it polls; real-time "
                  "clock only",
                  valid::inRange(0.0, 1.0)) {
  registerProperty(spinWindow_);
}

void SporadicActivity::addSubscriber(SubscriberBase& s, Callback cb) {
  VariantActivity::addSubscriber(s, {});
  if (cb) {
    s.setListener(this);
    triggers_.push_back(Trigger{&s, std::move(cb)});
  }
}

void SporadicActivity::prepareRun() {
  std::lock_guard<std::mutex> lock(eventsMutex_);
  size_t capacity = 0;
  for (Trigger& t : triggers_) {
    capacity += t.sub->semantics().kind == Semantics::Kind::Latest ? 1 : t.sub->semantics().depth;
    t.pending = false;
  }
  events_.assign(capacity, 0);
  head_ = 0;
  queued_.store(0);
  cancelTimer();  // a timer of an earlier run does not carry over
}

void SporadicActivity::onSample(SubscriberBase& sub) {
  {
    std::lock_guard<std::mutex> lock(eventsMutex_);
    size_t index = 0;
    while (index < triggers_.size() && triggers_[index].sub != &sub) ++index;
    if (index == triggers_.size() || events_.empty()) return;
    Trigger& t = triggers_[index];
    if (t.sub->semantics().kind == Semantics::Kind::Latest) {
      if (t.pending) return;
      t.pending = true;
    }
    const size_t count = queued_.load(std::memory_order_relaxed);
    if (count == events_.size()) return;  // cannot happen: sized for every queue slot
    events_[(head_ + count) % events_.size()] = index;
    queued_.store(count + 1, std::memory_order_release);
  }
  clock().wake(slot_);
}

namespace {
inline void cpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}
}  // namespace

bool SporadicActivity::spinUntil(std::chrono::steady_clock::time_point until) {
  // Reading the time costs more than a poll, so look at it every few dozen polls.
  for (unsigned polls = 1;; ++polls) {
    if (queued_.load(std::memory_order_acquire) > 0) return true;
    if (stopRequested()) return false;
    if (polls % 64 == 0 && std::chrono::steady_clock::now() >= until) return false;
    cpuRelax();
  }
}

void SporadicActivity::startTimer(Duration after, Callback cb) {
  timerDeadline_ = clock().now() + after;
  timerCallback_ = std::move(cb);
}

void SporadicActivity::cancelTimer() {
  timerDeadline_ = kForever;
  timerCallback_ = nullptr;
}

void SporadicActivity::run() {
  const std::function<bool()> ready = [this] {
    return stopRequested() || queued_.load(std::memory_order_acquire) > 0;
  };
  const auto spinWindow = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      fromSeconds(spinWindow_.get()));
  const bool spin = spinWindow.count() > 0 && clock().isRealTime();
  if (spinWindow.count() > 0 && !spin)
    logger()->info("SpinWindow ignored: the {} clock does not advance while a thread polls",
                   clock().name());
  auto spinEnd = std::chrono::steady_clock::time_point::min();
  while (!stopRequested()) {
    if (spin && queued_.load(std::memory_order_acquire) == 0 && spinUntil(spinEnd))
      spinHits_.fetch_add(1, std::memory_order_relaxed);
    else
      clock().waitUntil(slot_, timerDeadline_, ready);
    if (stopRequested()) break;
    if (timerRunning() && clock().now() >= timerDeadline_) {
      Callback cb = std::move(timerCallback_);
      cancelTimer();  // before the callback, which may start it again
      installPendingFunctionalities();
      if (!guard("timer", [&] {
            cb(this);
            return Status::Ok();
          }))
        return;
      continue;
    }
    size_t index = 0;
    {
      std::lock_guard<std::mutex> lock(eventsMutex_);
      const size_t count = queued_.load(std::memory_order_relaxed);
      if (count == 0) continue;
      index = events_[head_];
      head_ = (head_ + 1) % events_.size();
      queued_.store(count - 1, std::memory_order_release);
      triggers_[index].pending = false;
    }
    Trigger& t = triggers_[index];
    installPendingFunctionalities();
    if (!guard("callback", [&] {
          t.cb(this);
          return Status::Ok();
        }))
      return;
    callbacks_.fetch_add(1);
    if (spin) spinEnd = std::chrono::steady_clock::now() + spinWindow;
  }
}

}  // namespace star
