// A working plugin: greets with its Greeting property; setup fails when FailSetup is true.
#include "Greeter.hpp"
#include "star/Plugin.hpp"

namespace startest {

class PluginGreeter final : public Greeter {
 public:
  PluginGreeter() { registerProperty(greeting_, failSetup_); }
  std::string greet(const std::string& who) const override { return greeting_() + ", " + who; }

 protected:
  star::Status configureHook() override {
    if (failSetup_()) return star::Status::Failure("FailSetup is true");
    return star::Status::Ok();
  }

 private:
  star::VProperty<std::string> greeting_{"Greeting", "hello", "", "first word of the greeting"};
  star::VProperty<bool> failSetup_{"FailSetup", false, "", "make configureHook() fail"};
};

}  // namespace startest

STAR_EXPORT_PLUGIN(startest::PluginGreeter, startest::Greeter)
