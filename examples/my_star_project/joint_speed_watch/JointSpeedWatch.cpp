// JointSpeedWatch: a sporadic activity that reads every joint state, publishes each new peak
// joint speed on peak_speed, and ends the deployment, unsuccessfully, when a joint moves faster
// than MaxJointSpeed.
#include <cmath>
#include <nlohmann/json.hpp>

#include "PeakSpeed.hpp"
#include "star/Component.hpp"
#include "star/manipulation_msgs/JointState.hpp"

namespace my {

class WatchActivity final : public star::SporadicActivity {
 public:
  explicit WatchActivity(star::StarComponent& owner) : SporadicActivity(owner, "WatchActivity") {
    registerProperty(maxSpeed_);
    registerPublisher(peakOut_);
    // The callback runs in this activity's thread, once per sample the subscriber accepts.
    registerSubscriber(jointState_, [](star::VariantActivity* va) {
      static_cast<WatchActivity*>(va)->onJointState();
    });
  }

  // Read by the component once the activity's thread has ended.
  int seen() const { return seen_; }
  const PeakSpeed& peak() const { return peak_; }

 private:
  void onJointState();

  star::VProperty<double> maxSpeed_{"MaxJointSpeed", 3.0, "rad/s",
                                    "a faster joint ends the deployment, unsuccessfully",
                                    star::valid::positive()};
  // queue(16): every state counts (the default, latest, would keep only the newest).
  star::VSubscriber<star::manipulation_msgs::JointState> jointState_{"joint_state",
                                                                     star::Semantics::queue(16)};
  star::VPublisher<PeakSpeed> peakOut_{"peak_speed"};
  star::manipulation_msgs::JointState state_;  // read into, so that its vectors are reused
  PeakSpeed peak_;
  int seen_ = 0;
  bool ended_ = false;
};

class JointSpeedWatch final : public star::StarComponent {
 public:
  // deploymentDone is for the component itself; its activities end the run through this.
  void end(bool success, std::string reason) { deploymentDone(success, std::move(reason)); }

  void addResultFields(nlohmann::json& fields) override {
    fields["joint_states_seen"] = watch_.seen();
    fields["peak_joint"] = watch_.peak().joint;
    fields["peak_joint_speed_rad_s"] = watch_.peak().speed;
  }

 private:
  WatchActivity watch_{*this};
};

void WatchActivity::onJointState() {
  while (jointState_.read(state_) == star::ReadResult::NewData) {
    ++seen_;
    for (size_t j = 0; j < state_.velocities.size(); ++j) {
      const double speed = std::fabs(state_.velocities[j]);
      if (speed <= peak_.speed) continue;
      peak_ = {state_.stamp, static_cast<int>(j), speed};
      peakOut_.write(peak_);
    }
    if (peak_.speed > maxSpeed_() && !ended_) {
      ended_ = true;
      logger()->warn("joint {} at {:.3f} rad/s, above MaxJointSpeed {} rad/s", peak_.joint,
                     peak_.speed, maxSpeed_());
      const auto j = static_cast<size_t>(peak_.joint);
      const std::string joint =
          j < state_.names.size() ? state_.names[j] : "joint " + std::to_string(j);
      static_cast<JointSpeedWatch&>(component())
          .end(false, joint + " moved at " + std::to_string(peak_.speed) +
                          " rad/s, above MaxJointSpeed " + std::to_string(maxSpeed_()) + " rad/s");
    }
  }
}

}  // namespace my

STAR_EXPORT_COMPONENT(my::JointSpeedWatch)
