# ROS 1 as a wire: the framework's topics between processes (the transport plugin
# star_transport_ros) and what every user of roscpp here builds on (the bridge to the robot, the
# simulated robot node): the message and service types, generated to C++ by the ROS message
# generator (gencpp) from the .msg/.srv files here, without catkin, and the master URI check.
# fp_core_msgs must match the robot's own definitions exactly (ROS connects peers only when the
# md5 sums agree): test/ros pins every md5.
find_program(STAR_DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
set(STAR_GENCPP /usr/lib/gencpp/gen_cpp.py)
set(STAR_GENCPP_TEMPLATES /usr/share/gencpp)
set(STAR_ROS_MSG_OUT ${CMAKE_BINARY_DIR}/generated/ros)

# star_generate_ros_messages(PACKAGE name FILES a.msg b.srv ... SEARCH pkg:dir ...)
function(star_generate_ros_messages)
  cmake_parse_arguments(G "" "PACKAGE" "FILES;SEARCH" ${ARGN})
  set(includes)
  foreach(s ${G_SEARCH})
    list(APPEND includes -I ${s})
  endforeach()
  set(headers)
  foreach(f ${G_FILES})
    get_filename_component(name ${f} NAME_WE)
    set(out ${STAR_ROS_MSG_OUT}/${G_PACKAGE}/${name}.h)
    add_custom_command(OUTPUT ${out}
      COMMAND ${STAR_DEBIAN_PYTHON} ${STAR_GENCPP} ${CMAKE_CURRENT_SOURCE_DIR}/${f}
              -p ${G_PACKAGE} -o ${STAR_ROS_MSG_OUT}/${G_PACKAGE} -e ${STAR_GENCPP_TEMPLATES}
              ${includes}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f}
      COMMENT "gencpp ${G_PACKAGE}/${name}"
      VERBATIM)
    list(APPEND headers ${out})
  endforeach()
  add_custom_target(${G_PACKAGE}_generate DEPENDS ${headers})
  add_library(${G_PACKAGE} INTERFACE)
  add_dependencies(${G_PACKAGE} ${G_PACKAGE}_generate)
  target_include_directories(${G_PACKAGE} INTERFACE ${STAR_ROS_MSG_OUT})
  target_link_libraries(${G_PACKAGE} INTERFACE PkgConfig::ROSCPP)
endfunction()

set(fp_msgs msg/JointAngles.msg msg/OrientationNautical.msg msg/Pose.msg)
set(fp_srvs srv/Initialize.srv srv/Calibrate.srv srv/RequestData.srv srv/MoveJoint.srv
  srv/SimplePath.srv srv/GetStatus.srv srv/GetListFloat.srv srv/IsMotorMoving.srv
  srv/ForwardKinematics.srv)
list(TRANSFORM fp_msgs PREPEND fp_core_msgs/)
list(TRANSFORM fp_srvs PREPEND fp_core_msgs/)
star_generate_ros_messages(PACKAGE fp_core_msgs FILES ${fp_msgs} ${fp_srvs}
  SEARCH fp_core_msgs:${CMAKE_CURRENT_SOURCE_DIR}/fp_core_msgs/msg
         geometry_msgs:/usr/share/geometry_msgs/msg
         std_msgs:/usr/share/std_msgs/msg)

# The project's own types for framework topics over ROS.
# PlannedTrajectory, StopCommand and RecoverCommand: plan / execute / stop / recover (the driver
# contract), so that a web view in another process drives the driver over ROS; JogCommand: a
# gamepad node or a rospy script jogs the arm (docs/jogging.md).
star_generate_ros_messages(PACKAGE star_manipulation_msgs
  FILES star_manipulation_msgs/msg/ToolMotionCommand.msg star_manipulation_msgs/msg/ArmStatus.msg
        star_manipulation_msgs/msg/PlannedTrajectory.msg
        star_manipulation_msgs/msg/StopCommand.msg star_manipulation_msgs/msg/RecoverCommand.msg
        star_manipulation_msgs/msg/JogCommand.msg
  SEARCH star_manipulation_msgs:${CMAKE_CURRENT_SOURCE_DIR}/star_manipulation_msgs/msg
         geometry_msgs:/usr/share/geometry_msgs/msg
         trajectory_msgs:/usr/share/trajectory_msgs/msg
         std_msgs:/usr/share/std_msgs/msg)

# What every user of roscpp here shares: the master URI check before ros::init.
add_library(star_ros_common INTERFACE)
target_include_directories(star_ros_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# The ROS transport: framework topics as ROS topics, loaded as plugin star_transport_ros.
pkg_check_modules(SENSOR_MSGS REQUIRED IMPORTED_TARGET sensor_msgs)
pkg_check_modules(TRAJECTORY_MSGS REQUIRED IMPORTED_TARGET trajectory_msgs)
pkg_check_modules(NAV_MSGS REQUIRED IMPORTED_TARGET nav_msgs)  # a viewer's Path (RViz)
pkg_check_modules(VISUALIZATION_MSGS REQUIRED IMPORTED_TARGET visualization_msgs)  # MarkerArray
add_library(star_transport_ros MODULE RosTransport.cpp)
target_link_libraries(star_transport_ros PRIVATE star_interfaces star_ros_common
  star_manipulation_msgs
  PkgConfig::SENSOR_MSGS PkgConfig::TRAJECTORY_MSGS PkgConfig::NAV_MSGS
  PkgConfig::VISUALIZATION_MSGS star_eigen_frames)  # Eigen: pose and quaternion conversions
