# Jogging: each period's setpoint of an arm that follows jog commands, slowing and stopping by
# itself (docs/jogging.md). Value types on the interfaces; Eigen inside only. Static (and
# position-independent): it goes into the driver's module, so there is nothing more to install.
add_library(star_jogging STATIC src/JogController.cpp)
set_target_properties(star_jogging PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(star_jogging PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(star_jogging PUBLIC star_interfaces star_trajectory PRIVATE Eigen3::Eigen)
