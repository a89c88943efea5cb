#pragma once
// A functionality is an interface an activity uses (kinematics, an arm); a plugin fills it.
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "star/Clock.hpp"
#include "star/Logging.hpp"
#include "star/Property.hpp"
#include "star/Status.hpp"

namespace star {

// What the framework hands a plugin before configureHook().
struct FunctionalityContext {
  Clock* clock = nullptr;
  Logger logger;
  std::string path;  // Component.Functionality, for messages
};

class Functionality {
 public:
  virtual ~Functionality() = default;
  Functionality() = default;
  Functionality(const Functionality&) = delete;
  Functionality& operator=(const Functionality&) = delete;

  PropertySet& properties() { return properties_; }

  // Framework side: called once, after the plugin's properties were applied.
  Status configure(FunctionalityContext ctx) {
    context_ = std::move(ctx);
    return configureHook();
  }

  // Releases what configureHook() acquired; called before the object is destroyed.
  virtual void cleanupHook() {}

  // Files configureHook() read besides its properties (e.g. a scene of obstacles). A reload swaps
  // the object when one of them changed, even if no property did. Called after configureHook().
  virtual std::vector<std::string> inputFiles() const { return {}; }

 protected:
  // Reads the properties and prepares everything the calls will need.
  virtual Status configureHook() { return Status::Ok(); }

  template <class... T>
  void registerProperty(VProperty<T>&... p) {  // one or more
    (properties_.add(p), ...);
  }
  const FunctionalityContext& context() const { return context_; }
  Clock& clock() const { return *context_.clock; }
  const Logger& logger() const { return context_.logger; }

 private:
  PropertySet properties_;
  FunctionalityContext context_;
};

class FunctionalitySlot {
 public:
  FunctionalitySlot(std::string name, std::string defaultPlugin, std::string interfaceName)
      : name_(std::move(name)),
        defaultPlugin_(defaultPlugin),
        plugin_(std::move(defaultPlugin)),
        interface_(std::move(interfaceName)) {}
  virtual ~FunctionalitySlot() = default;
  const std::string& name() const { return name_; }
  // The plugin the code names, used when the cfg names none.
  const std::string& defaultPlugin() const { return defaultPlugin_; }
  std::string plugin() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return plugin_;
  }
  void setPlugin(std::string p) {
    std::lock_guard<std::mutex> lock(mutex_);
    plugin_ = std::move(p);
  }
  const std::string& interfaceName() const { return interface_; }
  virtual Functionality* base() const = 0;
  // The object's inputFiles() and their fingerprints, taken by the thread that set it up (the
  // reload thread must not touch an object another thread may be installing).
  using Inputs = std::vector<std::pair<std::string, std::string>>;
  void setInputs(Inputs inputs) {
    std::lock_guard<std::mutex> lock(mutex_);
    inputs_ = std::move(inputs);
  }
  Inputs inputs() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return inputs_;
  }
  // Dismisses and drops the object, and one offered but not yet installed.
  void reset() {
    std::shared_ptr<void> pending;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending.swap(pending_);
      hasPending_.store(false);
    }
    if (pending) as(pending)->cleanupHook();
    drop();
  }
  // `raw` points to the interface type (the loader checked its name).
  virtual void assign(std::shared_ptr<void> raw) = 0;
  virtual Functionality* as(const std::shared_ptr<void>& raw) const = 0;

  // A run-time swap in two steps: any thread offers a set-up object; the owning activity's
  // thread installs it between two updateHook() calls (or callbacks), so a task never sees two
  // plugins. The old object is dismissed there.
  void offer(std::shared_ptr<void> raw, std::string plugin) {
    std::shared_ptr<void> superseded;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      superseded.swap(pending_);
      pending_ = std::move(raw);
      pendingPlugin_ = std::move(plugin);
      hasPending_.store(true, std::memory_order_release);
    }
    if (superseded) as(superseded)->cleanupHook();
  }
  // True if an offered object was installed. One atomic load when there is none.
  bool installPending() {
    if (!hasPending_.load(std::memory_order_acquire)) return false;
    std::shared_ptr<void> raw;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      raw.swap(pending_);
      plugin_ = pendingPlugin_;
      hasPending_.store(false);
    }
    if (!raw) return false;
    drop();
    assign(std::move(raw));
    return true;
  }

 protected:
  virtual void drop() = 0;  // dismisses and releases the installed object

 private:
  std::string name_, defaultPlugin_;
  mutable std::mutex mutex_;
  std::string plugin_;
  std::string interface_;
  std::shared_ptr<void> pending_;
  std::string pendingPlugin_;
  Inputs inputs_;
  std::atomic<bool> hasPending_{false};
};

// An activity's handle on a functionality of interface I; filled at configure time.
template <class I>
class VFunctionality final : public FunctionalitySlot {
 public:
  VFunctionality(std::string name, std::string defaultPlugin)
      : FunctionalitySlot(std::move(name), std::move(defaultPlugin), I::kInterfaceName) {}
  I* operator->() const { return impl_.get(); }
  I& get() const { return *impl_; }
  explicit operator bool() const { return impl_ != nullptr; }
  Functionality* base() const override { return impl_.get(); }
  void assign(std::shared_ptr<void> raw) override {
    impl_ = std::shared_ptr<I>(raw, static_cast<I*>(raw.get()));
  }
  Functionality* as(const std::shared_ptr<void>& raw) const override {
    return static_cast<I*>(raw.get());
  }

 protected:
  void drop() override {
    if (impl_) impl_->cleanupHook();
    impl_.reset();
  }

 private:
  std::shared_ptr<I> impl_;
};

}  // namespace star
