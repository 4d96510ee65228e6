# Fuzz targets (tools/fuzz.sh builds them with clang and libFuzzer) are replayed by the
# test suite with the normal compiler: each corpus in tests/fuzz/corpus/NAME runs
# through the target's entry function (tests/fuzz/replay_main.cc) as ctest fuzz_replay.NAME.
#
#   dexwrench_add_fuzz_replay(NAME mesh SOURCES fuzz_mesh.cc [LIBS ...])
function(dexwrench_add_fuzz_replay)
  cmake_parse_arguments(F "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT BUILD_TESTING)
    return()
  endif()
  add_executable(fuzz_replay_${F_NAME} ${CMAKE_SOURCE_DIR}/tests/fuzz/replay_main.cc ${F_SOURCES})
  target_link_libraries(fuzz_replay_${F_NAME} PRIVATE dexwrench_core ${F_LIBS})
  target_include_directories(fuzz_replay_${F_NAME} PRIVATE ${CMAKE_SOURCE_DIR}/tests/fuzz)
  set_property(GLOBAL APPEND PROPERTY DW_FUZZ_REPLAYS ${F_NAME})
endfunction()
