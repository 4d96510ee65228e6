add_executable(dexwrench_bench_gws bench_gws.cc)
target_link_libraries(dexwrench_bench_gws PRIVATE dexwrench_core)
set_target_properties(dexwrench_bench_gws PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# Every load of exported scenes run its full length (tools/bench/rest_rule.py reads it).
if(TARGET dexwrench_mujoco)
  add_executable(dexwrench_load_replay load_replay.cc)
  target_link_libraries(dexwrench_load_replay PRIVATE dexwrench_mujoco)
  set_target_properties(dexwrench_load_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
