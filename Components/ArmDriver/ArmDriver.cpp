// ArmDriver: moves the arm's tool to commanded poses (ToolControlActivity) and streams the
// resulting trajectories to the arm (JointControlActivity).
#include <nlohmann/json.hpp>

#include "JointControlActivity.hpp"
#include "ToolControlActivity.hpp"

namespace star::arm_driver {

class ArmDriver final : public StarComponent {
 public:
  // What the driver did in this run (deployments without ToolInput report only this).
  void addResultFields(nlohmann::json& fields) override {
    fields["late_cycles"] = jointControl_.lateCycles();
    fields["motions_done"] = jointControl_.motionsDone();
    fields["motions_failed"] = jointControl_.motionsFailed();
  }

 protected:
  // The arm is connected in JointControlActivity::startHook(): a new one would never be; and the
  // kinematics may change, between two periods, without harm.
  bool swappableAtRunTime(const std::string& name) const override { return name != "ArmInterface"; }

 private:
  JointControlActivity jointControl_{*this};
  ToolControlActivity toolControl_{*this};
};

}  // namespace star::arm_driver

STAR_EXPORT_COMPONENT(star::arm_driver::ArmDriver)
