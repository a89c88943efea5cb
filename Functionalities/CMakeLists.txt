add_subdirectory(common)
add_subdirectory(plugins/arm_prob3_kinematics)
add_subdirectory(tools)
add_subdirectory(plugins/arm_simulated)
