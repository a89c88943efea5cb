#pragma once
// The properties of straight lines every kinematics plugin shares: a plugin adds them to its
// property set and passes settings() to its LinePlanner. Their defaults are
// LinePlannerSettings' (one source).
#include <initializer_list>

#include "star/Property.hpp"
#include "star/planning/LinePlanner.hpp"

namespace star::planning {

struct LineProperties {
  static constexpr LinePlannerSettings kDefaults{};
  VProperty<double> eqRadius{"EqRadius", kDefaults.eqRadius, "m/rad",
                             "equivalent radius: how much path length one radian of tool "
                             "rotation counts for",
                             valid::inRange(1e-4, 10.0)};
  VProperty<double> pathStep{"PathStep", kDefaults.pathStep, "m", "distance between waypoints",
                             valid::inRange(1e-5, 0.1)};
  VProperty<double> rotationStep{"RotationStep", kDefaults.rotationStep, "rad",
                                 "rotation between waypoints", valid::inRange(1e-5, 0.5)};
  VProperty<double> pathTolerance{"PathTolerance", kDefaults.pathTolerance, "m",
                                  "largest distance of a point or a joint-space midpoint from "
                                  "the line",
                                  valid::inRange(1e-7, 0.1)};
  VProperty<double> rotationTolerance{"RotationTolerance", kDefaults.rotationTolerance, "rad",
                                      "largest orientation error of a point or a midpoint",
                                      valid::inRange(1e-7, 1.0)};
  VProperty<int> maxRestarts{"MaxRestarts", kDefaults.maxRestarts, "",
                             "attempts with a perturbed first seed", valid::inRange(0, 1000)};
  VProperty<double> restartPerturbation{"RestartPerturbation", kDefaults.restartPerturbation, "rad",
                                        "seed change per restart", valid::inRange(0.0, 1.0)};
  VProperty<int> maxSubdivisions{"MaxSubdivisions", kDefaults.maxSubdivisions, "",
                                 "halvings of a step before it counts as discontinuous",
                                 valid::inRange(0, 20)};
  VProperty<double> maxToolSpeed{"MaxToolSpeed", kDefaults.maxToolSpeed, "m/s",
                                 "tool speed along the line", valid::inRange(1e-4, 5.0)};
  VProperty<double> maxToolAcceleration{"MaxToolAcceleration", kDefaults.maxToolAcceleration,
                                        "m/s^2", "tool acceleration along the line",
                                        valid::inRange(1e-4, 50.0)};
  VProperty<double> maxToolJerk{"MaxToolJerk", kDefaults.maxToolJerk, "m/s^3",
                                "tool jerk along the line (0: a trapezoid, no jerk limit)",
                                valid::inRange(0.0, 1000.0)};
  VProperty<double> limitMargin{
      "LimitMargin", kDefaults.limitMargin, "",
      "fraction of the joint velocity, acceleration and jerk limits a planned "
      "motion (a line, the driver's joint motion) may use; the rest is "
      "headroom for tracking",
      valid::inRange(0.05, 1.0)};

  void addTo(PropertySet& set) {
    for (PropertyBase* p : std::initializer_list<PropertyBase*>{
             &eqRadius, &pathStep, &rotationStep, &pathTolerance, &rotationTolerance, &maxRestarts,
             &restartPerturbation, &maxSubdivisions, &maxToolSpeed, &maxToolAcceleration,
             &maxToolJerk, &limitMargin})
      set.add(*p);
  }

  LinePlannerSettings settings() const {
    LinePlannerSettings s;
    s.pathStep = pathStep();
    s.rotationStep = rotationStep();
    s.eqRadius = eqRadius();
    s.pathTolerance = pathTolerance();
    s.rotationTolerance = rotationTolerance();
    s.maxRestarts = maxRestarts();
    s.restartPerturbation = restartPerturbation();
    s.maxSubdivisions = maxSubdivisions();
    s.maxToolSpeed = maxToolSpeed();
    s.maxToolAcceleration = maxToolAcceleration();
    s.maxToolJerk = maxToolJerk();
    s.limitMargin = limitMargin();
    return s;
  }
};

}  // namespace star::planning
