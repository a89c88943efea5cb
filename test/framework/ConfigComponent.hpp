#pragma once
// A component with a property of every type the framework has, a component property that must
// be given, and a port of each direction: what the cfg tests and the cfg fuzz target configure.
#include "star/Component.hpp"

namespace startest {

class ConfigActivity final : public star::SporadicActivity {
 public:
  explicit ConfigActivity(star::StarComponent& c) : SporadicActivity(c, "Work") {
    registerProperty(gain, count, target, weights, label, enabled, path);
    registerPublisher(out);
    registerSubscriber(in);
  }
  star::VProperty<double> gain{"Gain", 1.0, "1", "a gain", star::valid::inRange(0.0, 10.0)};
  star::VProperty<int> count{"Count", 3, "", "a count", star::valid::inRange(1, 100)};
  star::VProperty<star::PoseRPY> target{"Target", {}, "m, rad", "a pose"};
  star::VProperty<std::vector<double>> weights{
      "Weights", {1, 1, 1}, "", "three weights", star::valid::sizeIs(3)};
  star::VProperty<std::string> label{"Label", "x", "", "a label"};
  star::VProperty<bool> enabled{"Enabled", false, "", "a switch"};
  star::VProperty<std::vector<star::PoseRPY>> path{"Path", {}, "m, rad", "poses"};
  star::VPublisher<double> out{"out"};
  star::VSubscriber<double> in{"in"};
};

class ConfigComponent final : public star::StarComponent {
 public:
  ConfigComponent() {
    registerProperty(required);
    setName("Comp");
  }
  star::VProperty<std::string> required{"Required",      "", "",
                                        "must be given", {}, star::Need::Required};
  ConfigActivity work{*this};
};

}  // namespace startest
