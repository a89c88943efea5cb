// ArmDriver: moves the arm's tool to commanded poses (ToolControlActivity) and streams the
// resulting trajectories to the arm (JointControlActivity).
#include "JointControlActivity.hpp"
#include "ToolControlActivity.hpp"

namespace star::arm_driver {

class ArmDriver final : public StarComponent {
  JointControlActivity jointControl_{*this};
  ToolControlActivity toolControl_{*this};
};

}  // namespace star::arm_driver

STAR_EXPORT_COMPONENT(star::arm_driver::ArmDriver)
