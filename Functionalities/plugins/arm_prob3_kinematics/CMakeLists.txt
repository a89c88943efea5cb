# The KDL kinematics plugin, library arm_prob3_kinematics.
add_library(arm_prob3_kinematics MODULE PluginArmPRob3Kinematics.cpp)
target_link_libraries(arm_prob3_kinematics PRIVATE star_kdl_chain star_planning)
