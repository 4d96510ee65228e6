# One GoogleTest executable: core tests, every plugin's *_test.cc, and the
# end-to-end CLI tests in this folder.
get_property(test_sources GLOBAL PROPERTY DW_TEST_SOURCES)
get_property(test_libs GLOBAL PROPERTY DW_TEST_LIBS)
get_property(plugin_targets GLOBAL PROPERTY DW_PLUGIN_TARGETS)
file(GLOB local_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)

add_executable(dexwrench_tests ${test_sources} ${local_tests} test_util.cc)
target_include_directories(dexwrench_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dexwrench_tests PRIVATE dexwrench_core dexwrench_testing ${test_libs}
                      GTest::gtest GTest::gmock GTest::gtest_main Eigen3::Eigen)
target_compile_definitions(dexwrench_tests PRIVATE
    DEXWRENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    DEXWRENCH_CLI="$<TARGET_FILE:dexwrench>"
    DEXWRENCH_TEST_PLUGIN_DIR="${DEXWRENCH_PLUGIN_OUTPUT_DIR}")
if(plugin_targets)
  add_dependencies(dexwrench_tests dexwrench ${plugin_targets})
endif()
# external_plugin_test.cc installs this build and builds examples/palm_direction against it.
target_compile_definitions(dexwrench_tests PRIVATE
    DEXWRENCH_BINARY_DIR="${CMAKE_BINARY_DIR}"
    DEXWRENCH_CMAKE_COMMAND="${CMAKE_COMMAND}"
    DEXWRENCH_CXX_COMPILER="${CMAKE_CXX_COMPILER}")

include(GoogleTest)
gtest_discover_tests(dexwrench_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "DEXWRENCH_PLUGIN_PATH=")
# The independent re-reading of exported scenes (plugins/eval_mujoco/mjcf_check.cc).
if(TARGET dexwrench_mjcf_check)
  add_dependencies(dexwrench_tests dexwrench_mjcf_check)
endif()

# Replays of the fuzz corpora (tests/fuzz).
add_subdirectory(fuzz)
