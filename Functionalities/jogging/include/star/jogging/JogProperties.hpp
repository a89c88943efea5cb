#pragma once
// The jog's properties, for the component that jogs (the driver) to add to its set: their
// defaults are JogSettings' (one source); the period and the limit margin come from the
// component and its kinematics, not from here.
#include <initializer_list>

#include "star/Property.hpp"
#include "star/jogging/JogController.hpp"

namespace star::jogging {

struct JogProperties {
  static constexpr JogSettings kDefaults{};
  VProperty<double> deadman{"JogDeadman", kDefaults.deadman_s, "s",
                            "no jog command for this long: a jerk-limited stop",
                            valid::inRange(0.01, 1.0)};
  VProperty<double> maxToolSpeed{"JogMaxToolSpeed", kDefaults.maxToolSpeed, "m/s",
                                 "fastest tool jog (0.25: ISO 10218-1's reduced speed)",
                                 valid::inRange(0.001, 1.0)};
  VProperty<double> maxToolAngularSpeed{"JogMaxToolAngularSpeed", kDefaults.maxToolAngularSpeed,
                                        "rad/s", "fastest tool rotation in a jog",
                                        valid::inRange(0.001, 3.0)};
  VProperty<double> singularSlowdown{"JogSingularSlowdown", kDefaults.singularSlowdown, "",
                                     "condition number of the Jacobian where a tool jog starts "
                                     "to slow",
                                     valid::inRange(1.0, 1e6)};
  VProperty<double> singularStop{"JogSingularStop", kDefaults.singularStop, "",
                                 "condition number where a tool jog towards a singularity stops",
                                 valid::inRange(1.0, 1e6)};
  VProperty<double> damping{"JogDamping", kDefaults.damping, "",
                            "largest damping of the least squares (at a singularity)",
                            valid::inRange(1e-6, 1.0)};
  VProperty<double> jointSlowdown{"JogJointSlowdown", kDefaults.jointSlowdown, "rad",
                                  "distance from a joint limit where a jog starts to slow",
                                  valid::inRange(0.001, 1.0)};
  VProperty<double> jointStop{"JogJointStop", kDefaults.jointStop, "rad",
                              "distance from a joint limit a jog comes to rest before",
                              valid::inRange(0.0001, 0.5)};
  VProperty<double> slowdownClearance{"JogSlowdownClearance", kDefaults.slowdownClearance, "m",
                                      "clearance (beyond the padding) where a jog towards an "
                                      "obstacle starts to slow",
                                      valid::inRange(0.001, 1.0)};
  VProperty<double> stopClearance{"JogStopClearance", kDefaults.stopClearance, "m",
                                  "clearance (beyond the padding) a jog comes to rest before",
                                  valid::inRange(0.0001, 0.5)};

  void addTo(PropertySet& set) {
    for (PropertyBase* p : std::initializer_list<PropertyBase*>{
             &deadman, &maxToolSpeed, &maxToolAngularSpeed, &singularSlowdown, &singularStop,
             &damping, &jointSlowdown, &jointStop, &slowdownClearance, &stopClearance})
      set.add(*p);
  }

  JogSettings settings(double period_s, double limitMargin) const {
    JogSettings s;
    s.period_s = period_s;
    s.limitMargin = limitMargin;
    s.deadman_s = deadman();
    s.maxToolSpeed = maxToolSpeed();
    s.maxToolAngularSpeed = maxToolAngularSpeed();
    s.singularSlowdown = singularSlowdown();
    s.singularStop = singularStop();
    s.damping = damping();
    s.jointSlowdown = jointSlowdown();
    s.jointStop = jointStop();
    s.slowdownClearance = slowdownClearance();
    s.stopClearance = stopClearance();
    return s;
  }
};

}  // namespace star::jogging
