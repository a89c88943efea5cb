# The planners, side by side: LINEAR (LinePlanner: a straight tool line on a plugin's FK/IK) and
# JOINT (a straight joint-space move to the clear joint solution nearest the arm, or a path around
# obstacles from a MotionPlanningInterface plugin: JointPath), and the
# collision check both use. KDL stays inside (Path_Line): no installed header includes it.
# Installed as star::planning.
add_library(star_planning SHARED src/LinePlanner.cpp src/JointMotion.cpp src/CollisionCheck.cpp
                          src/JointPath.cpp src/BlendedPath.cpp)
target_include_directories(star_planning PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(star_planning PUBLIC star_interfaces star_trajectory
  PRIVATE PkgConfig::KDL $<BUILD_INTERFACE:star_kdl_chain_headers>)
