# The DDS transport (label dds): every test runs in a network namespace of its own with only
# loopback, and Cyclone on loopback without multicast (run-confined.sh, the tests' emulator).
# The Fast DDS peer's types: the ROS 2 .msg definitions (ros2_msgs/, and the project's
# star_msgs) turned into IDL by msg_to_idl.py, then into C++ by fastddsgen, at build time,
# apart from the transport's own IDL.
find_package(fastrtps REQUIRED)
find_package(fastcdr REQUIRED)
find_program(STAR_FASTDDSGEN fastddsgen REQUIRED)
find_program(STAR_PYTHON3 python3 REQUIRED)

set(peer_gen ${CMAKE_CURRENT_BINARY_DIR}/peer)
set(peer_idl ${peer_gen}/idl)
file(GLOB peer_msg_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ros2_msgs/*/msg/*.msg
     ${CMAKE_SOURCE_DIR}/Transports/dds/star_msgs/msg/*.msg)
set(peer_types builtin_interfaces/msg/Time std_msgs/msg/Header geometry_msgs/msg/Point
    geometry_msgs/msg/Quaternion geometry_msgs/msg/Pose geometry_msgs/msg/PoseStamped
    sensor_msgs/msg/JointState star_msgs/msg/ArmStatus star_msgs/msg/JogCommand
    rmw_dds_common/msg/Gid rmw_dds_common/msg/NodeEntitiesInfo
    rmw_dds_common/msg/ParticipantEntitiesInfo)
set(peer_idl_files)
foreach(t ${peer_types})
  list(APPEND peer_idl_files ${peer_idl}/${t}.idl)
endforeach()
set(pkgs)
foreach(p builtin_interfaces std_msgs geometry_msgs sensor_msgs trajectory_msgs nav_msgs
    rmw_dds_common)
  list(APPEND pkgs ${CMAKE_CURRENT_SOURCE_DIR}/ros2_msgs/${p})
endforeach()
add_custom_command(OUTPUT ${peer_idl_files}
  COMMAND ${STAR_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/msg_to_idl.py ${peer_idl} ${pkgs}
          ${CMAKE_SOURCE_DIR}/Transports/dds/star_msgs
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/msg_to_idl.py ${peer_msg_files}
  COMMENT "msg_to_idl: the Fast DDS peer's IDL from the ROS 2 .msg definitions"
  VERBATIM)

set(peer_sources)
function(star_fastddsgen idl dir name)
  set(out ${dir}/${name}.cxx ${dir}/${name}.h ${dir}/${name}PubSubTypes.cxx
          ${dir}/${name}PubSubTypes.h)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${dir}
    COMMAND ${STAR_FASTDDSGEN} -typeros2 -replace -cs -I ${peer_idl} -d ${dir} ${idl}
    DEPENDS ${idl} ${peer_idl_files}
    COMMENT "fastddsgen ${name}"
    VERBATIM)
  set(peer_sources ${peer_sources} ${dir}/${name}.cxx ${dir}/${name}PubSubTypes.cxx PARENT_SCOPE)
endfunction()
foreach(t ${peer_types})
  get_filename_component(name ${t} NAME)
  get_filename_component(dir ${t} DIRECTORY)
  star_fastddsgen(${peer_idl}/${t}.idl ${peer_gen}/cxx/${dir} ${name})
endforeach()
star_fastddsgen(${CMAKE_CURRENT_SOURCE_DIR}/peer_idl/MalformedPose.idl ${peer_gen}/cxx MalformedPose)

add_executable(dds_fastdds_peer fastdds_peer.cpp ${peer_sources})
target_include_directories(dds_fastdds_peer PRIVATE ${peer_gen}/cxx)
target_link_libraries(dds_fastdds_peer PRIVATE fastrtps fastcdr nlohmann_json::nlohmann_json)
# What fastddsgen writes is not ours to keep warning-free.
target_compile_options(dds_fastdds_peer PRIVATE -Wno-unused-parameter -Wno-unused-variable
  -Wno-error)

add_executable(dds_tests test_dds.cpp)
target_include_directories(dds_tests PRIVATE ${CMAKE_SOURCE_DIR}/test/common)
target_link_libraries(dds_tests PRIVATE star_dds_conversions star_interfaces
  nlohmann_json::nlohmann_json GTest::gmock GTest::gtest_main)
target_compile_definitions(dds_tests PRIVATE
  STAR_BIN_DIR="${CMAKE_BINARY_DIR}/bin" STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_NODE_MODULES="${CMAKE_BINARY_DIR}/web/node_modules"
  STAR_DDS_PEER="$<TARGET_FILE:dds_fastdds_peer>")
add_dependencies(dds_tests dds_fastdds_peer star_transport_dds star-deploy arm_driver tool_input
  tcp_view
  arm_prob3_kinematics arm_simulated fcl_collision)
if(TARGET ompl_planning)  # the driver's MotionPlanner
  add_dependencies(dds_tests ompl_planning)
endif()
set_target_properties(dds_tests PROPERTIES
  CROSSCOMPILING_EMULATOR ${CMAKE_CURRENT_SOURCE_DIR}/run-confined.sh)

include(GoogleTest)
gtest_discover_tests(dds_tests
  PROPERTIES LABELS dds RUN_SERIAL TRUE  # the child processes' paths: test_dds.cpp's deploy()
  DISCOVERY_TIMEOUT 60)
