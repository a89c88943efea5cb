# Rules shared by the kinematics plugins (line sampling, continuity, limits, timing).
add_library(star_kinematics_common STATIC src/LinePlanner.cpp)
target_include_directories(star_kinematics_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(star_kinematics_common PUBLIC star_interfaces PkgConfig::KDL)
