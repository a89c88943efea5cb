# DDS as a wire: the framework's topics as DDS topics in the types ROS 2 puts on the wire
# (plugin star_transport_dds, over Eclipse Cyclone DDS). The IDL in idl/ is written from the
# ROS 2 message definitions (field order and types as ROS 2 has them, in the module and type
# names ROS 2's DDS layer gives them: pkg::msg::dds_::Name_) and from star_msgs/msg/*.msg, the
# project's own types; idlc (cyclonedds-tools) turns it into C at build time.
enable_language(C)  # what idlc generates
find_package(CycloneDDS REQUIRED)
find_program(STAR_IDLC idlc REQUIRED)

set(STAR_DDS_IDL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/idl)
set(STAR_DDS_GEN_DIR ${CMAKE_BINARY_DIR}/generated/dds)
set(STAR_DDS_IDL
  builtin_interfaces/msg/Time builtin_interfaces/msg/Duration
  std_msgs/msg/Header std_msgs/msg/String
  geometry_msgs/msg/Point geometry_msgs/msg/Quaternion geometry_msgs/msg/Pose
  geometry_msgs/msg/PoseStamped
  sensor_msgs/msg/JointState
  trajectory_msgs/msg/JointTrajectoryPoint trajectory_msgs/msg/JointTrajectory
  nav_msgs/msg/Path
  star_msgs/msg/ToolMotionCommand star_msgs/msg/ArmStatus star_msgs/msg/PlannedTrajectory
  star_msgs/msg/StopCommand star_msgs/msg/RecoverCommand star_msgs/msg/JogCommand
  rmw_dds_common/msg/Gid rmw_dds_common/msg/NodeEntitiesInfo
  rmw_dds_common/msg/ParticipantEntitiesInfo)
file(GLOB_RECURSE STAR_DDS_IDL_FILES CONFIGURE_DEPENDS ${STAR_DDS_IDL_DIR}/*.idl)
set(generated)
foreach(idl ${STAR_DDS_IDL})
  set(out ${STAR_DDS_GEN_DIR}/${idl}.c ${STAR_DDS_GEN_DIR}/${idl}.h)
  add_custom_command(OUTPUT ${out}
    COMMAND ${STAR_IDLC} -I ${STAR_DDS_IDL_DIR} -b ${STAR_DDS_IDL_DIR} -o ${STAR_DDS_GEN_DIR}
            ${STAR_DDS_IDL_DIR}/${idl}.idl
    DEPENDS ${STAR_DDS_IDL_FILES}  # an included file's change changes the type
    COMMENT "idlc ${idl}"
    VERBATIM)
  list(APPEND generated ${out})
endforeach()

# The generated C types and their descriptors (also for the tests' own DDS peers).
add_library(star_dds_msgs STATIC ${generated})
set_target_properties(star_dds_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(star_dds_msgs PUBLIC ${STAR_DDS_GEN_DIR})
target_link_libraries(star_dds_msgs PUBLIC CycloneDDS::ddsc)
target_compile_options(star_dds_msgs PRIVATE -Wno-unused-parameter)

add_library(star_dds_conversions STATIC DdsMessages.cpp CycloneLog.cpp NodeGraph.cpp)
set_target_properties(star_dds_conversions PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(star_dds_conversions PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(star_dds_conversions PUBLIC star_dds_msgs star_interfaces
  PRIVATE star_eigen_frames)

add_library(star_transport_dds MODULE DdsTransport.cpp)
target_link_libraries(star_transport_dds PRIVATE star_dds_conversions star_interfaces)
