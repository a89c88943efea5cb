# Jogging: each period's setpoint of an arm that follows jog commands, slowing and stopping by
# itself (docs/jogging.md). Value types on the interfaces; Eigen inside only.
add_library(star_jogging SHARED src/JogController.cpp)
target_include_directories(star_jogging PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(star_jogging PUBLIC star_interfaces star_trajectory PRIVATE Eigen3::Eigen)
