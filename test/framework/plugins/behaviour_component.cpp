// A component whose behaviour is set by properties, for star-deploy's exit-code and reload
// tests. Its Greeter functionality is asked every cycle; a new answer is logged.
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "Greeter.hpp"
#include "star/Component.hpp"

namespace startest {

class BehaviourActivity final : public star::PeriodicActivity {
 public:
  explicit BehaviourActivity(star::StarComponent& owner)
      : PeriodicActivity(owner, "BehaviourActivity", 0.01) {
    registerProperty(failAfter_, doneAfter_, doneSuccess_, hangInQuit_, slowInit_);
    registerFunctionality(greeter_);
  }
  std::function<void(bool)> onDone;
  int cycles() const { return cycles_; }  // read after the thread has ended

 protected:
  // A configuration that takes a while (as a big scene file does), for signals during it.
  star::Status configureHook() override {
    if (slowInit_() > 0) {
      logger()->info("configuring slowly ({} s)", slowInit_());
      std::this_thread::sleep_for(std::chrono::duration<double>(slowInit_()));
    }
    return star::Status::Ok();
  }
  star::Status updateHook(const star::Cycle& /*cycle*/) override {
    ++cycles_;
    if (std::string g = greeter_->greet("B"); g != lastGreeting_) {
      logger()->info("greets: {}", g);
      lastGreeting_ = std::move(g);
    }
    if (failAfter_() >= 0 && cycles_ > failAfter_())
      return star::Status::Failure("failing on purpose after " + std::to_string(failAfter_()) +
                                   " cycles");
    if (doneAfter_() >= 0 && cycles_ == doneAfter_() + 1) onDone(doneSuccess_());
    return star::Status::Ok();
  }
  star::Status stopHook() override {
    if (hangInQuit_() > 0)
      std::this_thread::sleep_for(std::chrono::duration<double>(hangInQuit_()));
    return star::Status::Ok();
  }

 private:
  star::VProperty<int> failAfter_{"FailAfter", -1, "cycles", "fail updateHook() after this many"};
  star::VProperty<int> doneAfter_{"DoneAfter", -1, "cycles", "report done after this many"};
  star::VProperty<bool> doneSuccess_{"DoneSuccess", true, "", "success flag reported with done"};
  star::VProperty<double> hangInQuit_{"HangInQuit", 0.0, "s", "sleep this long in stopHook()"};
  star::VProperty<double> slowInit_{"SlowInit", 0.0, "s", "sleep this long in configureHook()"};
  star::VFunctionality<Greeter> greeter_{"Greeter", "startest_greeter_plugin"};
  std::string lastGreeting_;
  int cycles_ = 0;
};

class BehaviourComponent final : public star::StarComponent {
 public:
  BehaviourComponent() {
    activity_.onDone = [this](bool ok) {
      ok_ = ok;
      deploymentDone(ok, ok ? "done on purpose" : "done unsuccessfully on purpose");
    };
  }
  void addResultFields(nlohmann::json& fields) override {
    if (ok_) fields["ok"] = *ok_;
    fields[name() + "_cycles"] = activity_.cycles();
  }

 private:
  BehaviourActivity activity_{*this};
  std::optional<bool> ok_;
};

}  // namespace startest

STAR_EXPORT_COMPONENT(startest::BehaviourComponent)
