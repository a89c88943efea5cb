# The runtime is one shared library, so that every component and plugin in a process shares
# the same code (and the same logging sink).
add_library(star_framework SHARED
  src/Activity.cpp
  src/Clock.cpp
  src/Component.cpp
  src/Deployment.cpp
  src/Logging.cpp
  src/PluginLoader.cpp
  src/PluginSetup.cpp
  src/Property.cpp
  src/Runtime.cpp
  src/SearchPath.cpp
  src/Topic.cpp
  src/TopicTypeName.cpp
  src/XmlFile.cpp
  # The configuration engine: cfg files read, laid over each other, applied to a component.
  src/config/ConfigFiles.cpp
  src/config/ConfigMerge.cpp
  src/config/ConfigParser.cpp
  src/config/Configurator.cpp)
target_include_directories(star_framework PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/internal ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(star_framework
  PUBLIC PkgConfig::SPDLOG Threads::Threads nlohmann_json::nlohmann_json tl::expected
  PRIVATE PkgConfig::TINYXML2 ${CMAKE_DL_LIBS})

# The framework's XML reading (star/XmlFile.hpp) for the plugins of this tree that read an XML
# file of their own (the collision scene). Not installed: its functions take tinyxml2's types,
# and no installed header names tinyxml2.
add_library(star_framework_xml INTERFACE)
target_include_directories(star_framework_xml INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
target_link_libraries(star_framework_xml INTERFACE star_framework PkgConfig::TINYXML2)

add_executable(star-deploy tools/star_deploy.cpp)
target_link_libraries(star-deploy PRIVATE star_framework CLI11::CLI11)
