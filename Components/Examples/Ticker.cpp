// Ticker: a periodic activity that publishes a numbered Tick every Period, Count times.
#include "Tick.hpp"
#include "star/Component.hpp"

namespace star::examples {

class TickActivity final : public PeriodicActivity {
 public:
  explicit TickActivity(StarComponent& owner) : PeriodicActivity(owner, "TickActivity", 0.1) {
    registerProperty(count_);
    registerPublisher(ticks_);
  }

 protected:
  Status updateHook(const Cycle& /*cycle*/) override {
    if (sent_ >= count_.get()) return Status::Ok();
    const Tick tick{++sent_, toSeconds(clock().now())};
    logger()->info("tick {} of {}", tick.sequence, count_.get());
    ticks_.write(tick);
    return Status::Ok();
  }

 private:
  VProperty<int> count_{"Count", 5, "", "ticks to send, then stay quiet",
                        valid::inRange(0, 1000000)};
  VPublisher<Tick> ticks_{"ticks"};
  int sent_ = 0;
};

class Ticker final : public StarComponent {
  TickActivity tick_{*this};
};

}  // namespace star::examples

STAR_EXPORT_COMPONENT(star::examples::Ticker)
