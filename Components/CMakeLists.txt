add_subdirectory(ArmDriver)
add_subdirectory(ToolInput)
add_subdirectory(TcpView)
add_subdirectory(WebView)
