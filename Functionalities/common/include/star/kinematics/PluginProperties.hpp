#pragma once
// The properties every kinematics plugin shares: where its chain comes from, and the rules of
// straight lines. A plugin adds them to its property set and reads them in setup().
#include <vector>

#include "star/Property.hpp"
#include "star/kinematics/LinePlanner.hpp"
#include "star/kinematics/UrdfChain.hpp"

namespace star::kinematics {

struct ChainProperties {
  VProperty<std::string> urdf{"Urdf", "prob3.urdf", "",
                              "URDF file, absolute or found on STAR_CFG_PATH"};
  VProperty<std::string> baseLink{"BaseLink", "base_link", "", "first link of the chain"};
  VProperty<std::string> tipLink{"TipLink", "tcp_link", "", "last link of the chain (the tool)"};
  VProperty<std::vector<double>> jointAcceleration{
      "JointAccelerationLimits",
      {2.61799, 2.61799, 4.36332, 3.49066, 3.49066, 6.98132},
      "rad/s^2",
      "per joint, base to tip (URDF has none; values from prob3.md)"};

  void addTo(PropertySet& set) {
    set.add(urdf);
    set.add(baseLink);
    set.add(tipLink);
    set.add(jointAcceleration);
  }
};

struct LineProperties {
  VProperty<double> eqRadius{"EqRadius", 0.2, "m/rad",
                             "equivalent radius: how much path length one radian of tool "
                             "rotation counts for",
                             valid::inRange(1e-4, 10.0)};
  VProperty<double> pathStep{"PathStep", 0.001, "m", "distance between waypoints",
                             valid::inRange(1e-5, 0.1)};
  VProperty<double> rotationStep{"RotationStep", 0.01, "rad", "rotation between waypoints",
                                 valid::inRange(1e-5, 0.5)};
  VProperty<double> pathTolerance{"PathTolerance", 0.001, "m",
                                  "largest distance of a point or a joint-space midpoint from "
                                  "the line",
                                  valid::inRange(1e-7, 0.1)};
  VProperty<double> rotationTolerance{"RotationTolerance", 0.01, "rad",
                                      "largest orientation error of a point or a midpoint",
                                      valid::inRange(1e-7, 1.0)};
  VProperty<int> maxRestarts{"MaxRestarts", 10, "", "attempts with a perturbed first seed",
                             valid::inRange(0, 1000)};
  VProperty<double> restartPerturbation{"RestartPerturbation", 0.05, "rad",
                                        "seed change per restart", valid::inRange(0.0, 1.0)};
  VProperty<int> maxSubdivisions{"MaxSubdivisions", 4, "",
                                 "halvings of a step before it counts as discontinuous",
                                 valid::inRange(0, 20)};
  VProperty<double> maxToolSpeed{"MaxToolSpeed", 0.25, "m/s", "tool speed along the line",
                                 valid::inRange(1e-4, 5.0)};
  VProperty<double> maxToolAcceleration{"MaxToolAcceleration", 0.5, "m/s^2",
                                        "tool acceleration along the line",
                                        valid::inRange(1e-4, 50.0)};
  VProperty<double> limitMargin{"LimitMargin", 0.8, "",
                                "fraction of the joint velocity and acceleration limits a planned "
                                "motion (a line, the driver's joint motion) may use; the rest is "
                                "headroom for tracking",
                                valid::inRange(0.05, 1.0)};

  void addTo(PropertySet& set) {
    for (PropertyBase* p : std::initializer_list<PropertyBase*>{
             &eqRadius, &pathStep, &rotationStep, &pathTolerance, &rotationTolerance, &maxRestarts,
             &restartPerturbation, &maxSubdivisions, &maxToolSpeed, &maxToolAcceleration,
             &limitMargin})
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
    s.limitMargin = limitMargin();
    return s;
  }
};

// Loads the chain named by `chain` (Urdf found on STAR_CFG_PATH) and checks the acceleration
// limits against it; fills names and limits.
Expected<UrdfChain> loadChain(const ChainProperties& chain, std::vector<std::string>& names,
                              JointLimits& limits);

}  // namespace star::kinematics
