// Printer: a sporadic activity that prints each Tick it receives; after Expect ticks it tells
// the runner that the deployment is done.
#include <nlohmann/json.hpp>

#include "Tick.hpp"
#include "star/Component.hpp"

namespace star::examples {

class PrintActivity final : public SporadicActivity {
 public:
  explicit PrintActivity(StarComponent& owner) : SporadicActivity(owner, "PrintActivity") {
    registerProperty(expect_);
    registerSubscriber(ticks_,
                       [](VariantActivity* va) { static_cast<PrintActivity*>(va)->onTick(); });
  }

 private:
  void onTick() {
    Tick tick;
    while (ticks_.read(tick) == ReadResult::NewData) {
      ++received_;
      lastSequence_ = tick.sequence;
      logger()->info("received tick {} sent at t={:.3f} s", tick.sequence, tick.time_s);
      if (received_ == expect_.get()) {
        // Ends the run: star-deploy stops every component and prints the result line.
        component().deploymentDone(true, "received " + std::to_string(received_) +
                                             " ticks, the last was " +
                                             std::to_string(tick.sequence));
        return;
      }
    }
  }

 public:
  // Read by the component after the thread has ended.
  int received() const { return received_; }
  int64_t lastSequence() const { return lastSequence_; }

 private:
  VProperty<int> expect_{"Expect", 5, "", "ticks to receive before the deployment is done",
                         valid::inRange(1, 1000000)};
  VSubscriber<Tick> ticks_{"ticks", Semantics::queue(16)};
  int received_ = 0;
  int64_t lastSequence_ = 0;
};

class Printer final : public StarComponent {
 public:
  // The ticks received so far, also when the run was interrupted.
  void addResultFields(nlohmann::json& fields) override {
    fields["ticks_received"] = print_.received();
    fields["last_sequence"] = print_.lastSequence();
  }

 private:
  PrintActivity print_{*this};
};

}  // namespace star::examples

STAR_EXPORT_COMPONENT(star::examples::Printer)
