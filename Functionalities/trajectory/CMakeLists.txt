# The trajectory module: time profiles and how a joint trajectory is sampled. Plain C++ on the
# message types (no KDL, no ROS), shared by the planners, the driver and the simulated arm;
# installed as star::trajectory.
add_library(star_trajectory SHARED src/TrapezoidProfile.cpp src/JerkLimitedProfile.cpp src/Sampling.cpp
  src/PathTiming.cpp
  src/PathBrake.cpp)
target_include_directories(star_trajectory PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(star_trajectory PUBLIC star_interfaces)
