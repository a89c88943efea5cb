# What `cmake --install build --prefix P` puts into P, the CMake package `star` that
# find_package(star) reads from there, and the Debian package of the same files (cpack -G DEB).
#
#   P/bin                  star-deploy, star-kinematics, myp-sim-node
#   P/lib                  libstar_framework.so, libstar_interfaces.so, libstar_trajectory.so,
#                          libstar_planning.so, libstar_kdl_chain.so
#                          libstar_probes.so (arm_simulated's ArmProbe, for tests; no header)
#   P/lib/star             the shipped components and plugins (STAR_PLUGIN_PATH)
#   P/lib/cmake/star       starConfig.cmake, starConfigVersion.cmake, starTargets.cmake
#   P/include/star         the public headers
#   P/share/star/cfg, urdf the shipped cfg files and the robot's URDF (STAR_CFG_PATH)
#   P/share/star/env-star.sh
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The package's minor version is the plugin ABI version: a plugin built against star 0.N loads in
# every 0.N.x and in no other (starConfigVersion.cmake says the same to find_package).
file(STRINGS ${PROJECT_SOURCE_DIR}/Framework/include/star/Plugin.hpp star_abi_line
     REGEX "kPluginAbiVersion = [0-9]+;")
string(REGEX MATCH "kPluginAbiVersion = ([0-9]+)" star_abi_line "${star_abi_line}")
set(star_abi "${CMAKE_MATCH_1}")
if(NOT PROJECT_VERSION_MINOR EQUAL star_abi)
  message(FATAL_ERROR "star's package version ${PROJECT_VERSION} does not match the plugin ABI "
          "version ${star_abi} (Framework/include/star/Plugin.hpp): a change of the public "
          "interface bumps both; set project(star VERSION 0.${star_abi}.0) in CMakeLists.txt")
endif()

set(STAR_INSTALL_PLUGINDIR ${CMAKE_INSTALL_LIBDIR}/star)
set(STAR_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/star)
set(STAR_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/star)

# The libraries a plugin or component links. Installed files find each other relative to their
# own place ($ORIGIN), so a prefix can be moved or unpacked anywhere.
set(star_libraries star_framework star_interfaces star_trajectory star_planning star_kdl_chain)
set_target_properties(star_framework PROPERTIES EXPORT_NAME framework)
set_target_properties(star_interfaces PROPERTIES EXPORT_NAME interfaces)
set_target_properties(star_trajectory PROPERTIES EXPORT_NAME trajectory)
set_target_properties(star_planning PROPERTIES EXPORT_NAME planning)
set_target_properties(star_kdl_chain PROPERTIES EXPORT_NAME kdl_chain)
set_target_properties(${star_libraries} PROPERTIES INSTALL_RPATH "$ORIGIN"
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${star_abi})
install(TARGETS ${star_libraries} EXPORT starTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The probes library (Probes/): the shipped arm_simulated links it for its ArmProbe. A test's
# business, so it is not exported and its header is not installed.
set_target_properties(star_probes PROPERTIES INSTALL_RPATH "$ORIGIN"
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${star_abi})
install(TARGETS star_probes LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# Installing never deletes, so an install over an older one would keep the headers this one no
# longer has, and a plugin that still includes one compiles and fails only when it is linked.
# include/star is the framework's alone: it is emptied first.
install(CODE "file(REMOVE_RECURSE \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_INCLUDEDIR}/star\")")
install(DIRECTORY Framework/include/star Interfaces/include/star
                  Functionalities/trajectory/include/star Functionalities/planning/include/star
                  Functionalities/kdl_chain/include/star
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

set(star_modules example_ticker example_printer arm_driver tool_input arm_prob3_kinematics
    arm_prob3_analytic_kinematics arm_simulated arm_prob3_ros fcl_collision ompl_planning
    star_transport_ros star_transport_dds)
list(APPEND star_modules joint_recorder)  # what star-deploy --record loads
set_target_properties(${star_modules} PROPERTIES INSTALL_RPATH "$ORIGIN/..")
install(TARGETS ${star_modules} LIBRARY DESTINATION ${STAR_INSTALL_PLUGINDIR})

set(star_tools star-deploy star-kinematics myp-sim-node)
set_target_properties(${star_tools} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS ${star_tools} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

install(DIRECTORY cfg urdf DESTINATION ${STAR_INSTALL_DATADIR})
file(RELATIVE_PATH STAR_DATA_TO_PREFIX /prefix/${STAR_INSTALL_DATADIR} /prefix)
configure_file(cmake/env-star.sh.in ${PROJECT_BINARY_DIR}/install/env-star.sh @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/install/env-star.sh DESTINATION ${STAR_INSTALL_DATADIR})

install(EXPORT starTargets NAMESPACE star:: DESTINATION ${STAR_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/starConfig.cmake.in ${PROJECT_BINARY_DIR}/install/starConfig.cmake
  INSTALL_DESTINATION ${STAR_INSTALL_CMAKEDIR}
  PATH_VARS STAR_INSTALL_PLUGINDIR STAR_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/install/starConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/install/starConfig.cmake
              ${PROJECT_BINARY_DIR}/install/starConfigVersion.cmake
        DESTINATION ${STAR_INSTALL_CMAKEDIR})

# The Debian package: `cpack -G DEB --config build/CPackConfig.cmake`. The libraries' runtime
# dependencies come from dpkg-shlibdeps; what the headers and the CMake package need to build a
# plugin is declared here, by hand (shlibdeps cannot see a header); tinyxml2 is not among them
# (no installed header names it), tl::expected is (Status.hpp's Expected<T> is built on it).
# cpack packs what was built (it builds nothing: the tests that run it run after the build).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME star)
set(CPACK_PACKAGE_VENDOR "STAR P-Rob 3 project")
set(CPACK_PACKAGE_CONTACT "STAR P-Rob 3 project <star@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "STAR component framework with the P-Rob 3 components, plugins, tools and CMake package")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION devel)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "pkg-config, libspdlog-dev, nlohmann-json3-dev, libexpected-dev, liborocos-kdl-dev, libeigen3-dev, liburdfdom-dev, liburdfdom-headers-dev")
include(CPack)
