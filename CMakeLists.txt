cmake_minimum_required(VERSION 3.16)
# The minor version is the plugin ABI version (star::kPluginAbiVersion; cmake/StarInstall.cmake
# checks it): a change of a public interface bumps both.
project(star LANGUAGES CXX VERSION 0.13.0)

# One plain-CMake build for the framework, interfaces, plugins, components, tools and tests.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_BUILD_RPATH ${CMAKE_BINARY_DIR}/lib)

if(DEFINED ENV{CI} AND "$ENV{CI}" STREQUAL "true")
  set(STAR_WERROR_DEFAULT ON)
else()
  set(STAR_WERROR_DEFAULT OFF)
endif()
option(STAR_WERROR "Treat warnings as errors" ${STAR_WERROR_DEFAULT})
set(STAR_SANITIZE "" CACHE STRING "Build with a sanitizer: thread or address")
option(STAR_FRAMEWORK_ONLY "Build only the framework and its tests (sanitizer builds)" OFF)
option(STAR_FUZZ "Build the fuzz targets with libFuzzer (clang), everything with coverage and ASan+UBSan" OFF)

# ccache (set-up installs it): the four build folders and every fresh clone on one machine
# share compiled objects. CCACHE_BASEDIR makes the cache key relative to the checkout, so a
# clone in another folder hits the same entries.
find_program(STAR_CCACHE ccache)
if(STAR_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR}
      ${STAR_CCACHE})
endif()

add_compile_options(-Wall -Wextra)
if(STAR_WERROR)
  add_compile_options(-Werror)
endif()
if(STAR_SANITIZE)
  add_compile_options(-fsanitize=${STAR_SANITIZE} -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${STAR_SANITIZE})
endif()
if(STAR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "STAR_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # The libraries get coverage for the fuzzer's guidance; the fuzz targets add -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
pkg_check_modules(SPDLOG REQUIRED IMPORTED_TARGET spdlog)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)  # the framework's result line, star-kinematics' output
find_package(tl-expected REQUIRED)  # star::Expected<T> (Status.hpp) is tl::expected

if(NOT STAR_FRAMEWORK_ONLY)
  # KDL, urdfdom and roscpp through pkg-config; kdl_parser linked directly, because its
  # pkg-config and CMake files pull in catkin/ament pieces that need a ROS workspace.
  pkg_check_modules(KDL REQUIRED IMPORTED_TARGET orocos-kdl)
  pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
  find_library(KDL_PARSER_LIBRARY NAMES kdl_parser REQUIRED)
  find_path(KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp REQUIRED)
  find_package(Eigen3 REQUIRED NO_MODULE)
  find_package(benchmark REQUIRED)
  pkg_check_modules(ROSCPP REQUIRED IMPORTED_TARGET roscpp)
endif()

enable_testing()

add_subdirectory(Framework)
add_subdirectory(Components/Examples)
if(NOT STAR_FRAMEWORK_ONLY)
  add_subdirectory(Interfaces)
  add_subdirectory(Probes)
  add_subdirectory(Transports/ros)
  add_subdirectory(Transports/dds)  # ROS 2 reach: the framework's topics on DDS (docs/ros2.md)
  add_subdirectory(Functionalities)
  add_subdirectory(Components)
  add_subdirectory(Simulators/myp_sim_node)
endif()
add_subdirectory(test)
if(NOT STAR_FRAMEWORK_ONLY)
  include(cmake/StarInstall.cmake)  # install rules, the CMake package, the .deb
endif()
