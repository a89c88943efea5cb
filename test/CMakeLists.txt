add_subdirectory(framework)
if(NOT STAR_FRAMEWORK_ONLY)
  add_subdirectory(kinematics)
endif()
