add_library(tcp_view MODULE TcpView.cpp TcpViewActivity.cpp SceneShapes.cpp)
target_link_libraries(tcp_view PRIVATE star_interfaces star_framework_xml nlohmann_json::nlohmann_json)
