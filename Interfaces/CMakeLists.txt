# What crosses a boundary: messages, functionality interfaces, Transform3D. No KDL, no ROS.
add_library(star_interfaces SHARED src/Transform3D.cpp src/Names.cpp
                                   src/Collision.cpp src/JointLimits.cpp)
target_include_directories(star_interfaces PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(star_interfaces PUBLIC star_framework PRIVATE Eigen3::Eigen)
