# The closed-form kinematics plugin, library arm_prob3_analytic_kinematics.
add_library(arm_prob3_analytic_kinematics MODULE PluginArmPRob3AnalyticKinematics.cpp
  Prob3Geometry.cpp)
target_link_libraries(arm_prob3_analytic_kinematics PRIVATE star_kdl_chain star_planning
  star_eigen_frames)
