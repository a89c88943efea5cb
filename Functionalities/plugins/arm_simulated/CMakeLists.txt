add_library(arm_simulated MODULE PluginArmSimulated.cpp)
target_link_libraries(arm_simulated PRIVATE star_interfaces star_trajectory)
target_link_libraries(arm_simulated PRIVATE star_probes)  # ArmProbe: what the tests read
