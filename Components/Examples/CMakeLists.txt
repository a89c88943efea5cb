# The framework's example deployment: two components exchanging a topic.
foreach(example ticker printer)
  string(SUBSTRING ${example} 0 1 first)
  string(TOUPPER ${first} first)
  string(SUBSTRING ${example} 1 -1 rest)
  add_library(example_${example} MODULE ${first}${rest}.cpp)
  target_link_libraries(example_${example} PRIVATE star_framework)
  target_include_directories(example_${example} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
