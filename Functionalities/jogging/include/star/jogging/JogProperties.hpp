#pragma once
// The jog's properties, for the component that jogs (the driver) to add to its set: one row per
// property names the JogSettings field it sets, whose value in JogSettings{} is its default (one
// source); the period and the limit margin come from the component and its kinematics, not from
// here.
#include <array>
#include <optional>

#include "star/Property.hpp"
#include "star/jogging/JogController.hpp"

namespace star::jogging {

class JogProperties {
 public:
  JogProperties() {
    static const JogSettings defaults{};
    for (size_t i = 0; i < kRows.size(); ++i) {
      const Row& r = kRows[i];
      properties_[i].emplace(r.name, defaults.*r.field, r.unit, r.doc,
                             valid::inRange(r.low, r.high));
    }
  }

  void addTo(PropertySet& set) {
    for (auto& p : properties_) set.add(*p);
  }

  JogSettings settings(double period_s, double limitMargin) const {
    JogSettings s;
    s.period_s = period_s;
    s.limitMargin = limitMargin;
    for (size_t i = 0; i < kRows.size(); ++i) s.*kRows[i].field = (*properties_[i])();
    return s;
  }

  double deadman() const { return (*properties_[0])(); }

 private:
  struct Row {
    const char* name;
    double JogSettings::*field;
    const char* unit;
    const char* doc;
    double low, high;  // the range a value must lie in
  };
  static constexpr std::array<Row, 11> kRows{{
      {"JogDeadman", &JogSettings::deadman_s, "s",
       "no jog command for this long: a jerk-limited stop", 0.01, 1.0},
      {"JogMaxToolSpeed", &JogSettings::maxToolSpeed, "m/s",
       "fastest tool jog (0.25: ISO 10218-1's reduced speed)", 0.001, 1.0},
      {"JogMaxToolAngularSpeed", &JogSettings::maxToolAngularSpeed, "rad/s",
       "fastest tool rotation in a jog", 0.001, 3.0},
      {"JogSingularSlowdown", &JogSettings::singularSlowdown, "",
       "condition number of the Jacobian where a tool jog starts to slow", 1.0, 1e6},
      {"JogSingularStop", &JogSettings::singularStop, "",
       "condition number where a tool jog towards a singularity stops", 1.0, 1e6},
      {"JogDamping", &JogSettings::damping, "",
       "largest damping of the least squares (at a singularity)", 1e-6, 1.0},
      {"JogJointSlowdown", &JogSettings::jointSlowdown, "rad",
       "distance from a joint limit where a jog starts to slow", 0.001, 1.0},
      {"JogJointStop", &JogSettings::jointStop, "rad",
       "distance from a joint limit a jog comes to rest before", 0.0001, 0.5},
      {"JogSlowdownClearance", &JogSettings::slowdownClearance, "m",
       "clearance (beyond the padding) where a jog towards an obstacle starts to slow", 0.001, 1.0},
      {"JogSelfSlowdownClearance", &JogSettings::selfSlowdownClearance, "m",
       "the same for two of the arm's own links (each padded)", 0.001, 1.0},
      {"JogStopClearance", &JogSettings::stopClearance, "m",
       "clearance (beyond the padding) a jog comes to rest before", 0.0001, 0.5},
  }};
  static_assert(kRows[0].field == &JogSettings::deadman_s, "deadman() reads the first row");
  std::array<std::optional<VProperty<double>>, kRows.size()> properties_;
};

}  // namespace star::jogging
