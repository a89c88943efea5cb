# Probes: what a simulated functionality tells a test about what it received, beyond its
# interface (ArmProbe: the simulated arm's counts of the driver's calls). A test reaches one with
# dynamic_cast from the plugin's object, so its type_info lives once, in this shared library,
# which the plugin and the test both link. Shipped with the plugin that needs it; its header is
# the tests' and is not installed.
add_library(star_probes SHARED src/ArmProbe.cpp)
target_include_directories(star_probes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
