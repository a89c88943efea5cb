add_subdirectory(framework)
