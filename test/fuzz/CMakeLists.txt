# Fuzz targets (libFuzzer's LLVMFuzzerTestOneInput). With STAR_FUZZ (clang, scripts/fuzz.sh)
# each links libFuzzer and the whole build carries coverage and sanitizers; otherwise each links
# fuzz_replay_main.cpp and ctest replays the corpus plus deterministic mutations (label fuzz).
set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(fuzz_targets cfg urdf kinematics kinematics_cli)
set(replay_mutations_cfg 50000)
set(replay_mutations_urdf 1500)
set(replay_mutations_kinematics 3000)
set(replay_mutations_kinematics_cli 1500)
if(STAR_SANITIZE)
  # The sanitizer build replays every corpus input but a tenth of the mutations: the same
  # contracts under ASan/LSan within the CI budget.
  foreach(name ${fuzz_targets})
    math(EXPR replay_mutations_${name} "${replay_mutations_${name}} / 10")
  endforeach()
endif()

foreach(name ${fuzz_targets})
  set(target fuzz_${name})
  add_executable(${target} ${target}.cpp)
  target_compile_definitions(${target} PRIVATE STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             STAR_FUZZ_PLUGIN_DIR="${CMAKE_BINARY_DIR}/lib")
  if(STAR_FUZZ)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${target} PRIVATE fuzz_replay_main.cpp)
    add_test(NAME fuzz.${name}.replay
             COMMAND ${target} --mutations ${replay_mutations_${name}} ${corpus}/${name})
    set_tests_properties(fuzz.${name}.replay PROPERTIES LABELS fuzz TIMEOUT 600)
  endif()
endforeach()

target_link_libraries(fuzz_cfg PRIVATE star_framework)
target_include_directories(fuzz_cfg PRIVATE ${CMAKE_SOURCE_DIR}/test/framework)
target_link_libraries(fuzz_kinematics_cli PRIVATE star_kinematics_cli nlohmann_json::nlohmann_json)
foreach(target fuzz_urdf fuzz_kinematics fuzz_kinematics_cli)
  target_link_libraries(${target} PRIVATE star_framework star_interfaces)
  # The plugins are loaded at run time, not linked: build them with the target.
  add_dependencies(${target} arm_prob3_kinematics arm_prob3_analytic_kinematics fcl_collision)
endforeach()
