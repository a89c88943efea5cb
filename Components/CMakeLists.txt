add_subdirectory(ArmDriver)
add_subdirectory(ToolInput)
