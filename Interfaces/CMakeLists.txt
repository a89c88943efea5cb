# What crosses a boundary: messages, functionality interfaces, Transform3D. No KDL, no ROS.
add_library(star_interfaces SHARED src/Transform3D.cpp src/Names.cpp
                                   src/Collision.cpp src/JointLimits.cpp src/JogCommand.cpp
                                   src/ToolJacobian.cpp)
target_include_directories(star_interfaces PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/eigen/include)
target_link_libraries(star_interfaces PUBLIC star_framework PRIVATE Eigen3::Eigen)

# Transform3D <-> Eigen (header only, star/eigen/EigenFrames.hpp) for the code that does its math
# with Eigen; apart from the public headers, so that Eigen stays out of them. Not installed.
add_library(star_eigen_frames INTERFACE)
target_include_directories(star_eigen_frames INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/eigen/include)
target_link_libraries(star_eigen_frames INTERFACE star_interfaces Eigen3::Eigen)
