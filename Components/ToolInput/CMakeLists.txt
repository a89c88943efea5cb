add_library(tool_input MODULE ToolInput.cpp)
target_link_libraries(tool_input PRIVATE star_interfaces nlohmann_json::nlohmann_json)
