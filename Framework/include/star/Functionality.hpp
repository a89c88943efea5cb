#pragma once
// A functionality is an interface an activity uses (kinematics, an arm); a plugin fills it.
#include <memory>
#include <string>

#include "star/Clock.hpp"
#include "star/Logging.hpp"
#include "star/Property.hpp"
#include "star/Status.hpp"

namespace star {

// What the framework hands a plugin before setup().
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
  Status start(FunctionalityContext ctx) {
    context_ = std::move(ctx);
    return setup();
  }

  // Releases what setup() acquired; called before the object is destroyed.
  virtual void dismiss() {}

 protected:
  // Reads the properties and prepares everything the calls will need.
  virtual Status setup() { return Status::Ok(); }

  template <class T>
  void registerProperty(VProperty<T>& p) {
    properties_.add(p);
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
        plugin_(std::move(defaultPlugin)),
        interface_(std::move(interfaceName)) {}
  virtual ~FunctionalitySlot() = default;
  const std::string& name() const { return name_; }
  const std::string& plugin() const { return plugin_; }
  void setPlugin(std::string p) { plugin_ = std::move(p); }
  const std::string& interfaceName() const { return interface_; }
  virtual Functionality* base() const = 0;
  virtual void reset() = 0;
  // `raw` points to the interface type (the loader checked its name).
  virtual void assign(std::shared_ptr<void> raw) = 0;

 private:
  std::string name_, plugin_, interface_;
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
  void reset() override {
    if (impl_) impl_->dismiss();
    impl_.reset();
  }
  void assign(std::shared_ptr<void> raw) override {
    impl_ = std::shared_ptr<I>(raw, static_cast<I*>(raw.get()));
  }

 private:
  std::shared_ptr<I> impl_;
};

}  // namespace star
