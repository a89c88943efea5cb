# WebView: the HTTP server (cpp-httplib, Debian's libcpp-httplib-dev) and the page. The page's
# npm libraries are installed by scripts/setup.sh (npm ci) into build/web/node_modules.
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_library(web_view MODULE WebView.cpp WebServer.cpp EventHub.cpp CommandDesk.cpp
  MessageJson.cpp Token.cpp Gate.cpp RequestHead.cpp UntrustedText.cpp)
target_link_libraries(web_view PRIVATE star_interfaces star_framework_xml PkgConfig::CPP_HTTPLIB
  nlohmann_json::nlohmann_json)
target_compile_definitions(web_view PRIVATE
  STAR_WEB_PAGE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/page"
  STAR_WEB_LIBRARY_DIR="${CMAKE_BINARY_DIR}/web/node_modules")
