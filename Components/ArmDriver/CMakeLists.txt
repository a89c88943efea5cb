add_library(arm_driver MODULE ArmDriver.cpp JointControlActivity.cpp ToolControlActivity.cpp
  CollisionGuard.cpp
  JointMotion.cpp)
target_link_libraries(arm_driver PRIVATE star_interfaces)
