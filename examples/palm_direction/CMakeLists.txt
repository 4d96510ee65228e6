# energy.palm_direction, built outside the dexwrench tree against an installed dexwrench:
#
#   cmake -S examples/palm_direction -B build-palm -DCMAKE_PREFIX_PATH=/path/to/prefix
#   cmake --build build-palm
#   DEXWRENCH_PLUGIN_PATH=$PWD/build-palm/plugins dexwrench plugins energy.palm_direction
cmake_minimum_required(VERSION 3.20)
project(palm_direction LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(dexwrench 0.1 REQUIRED)

# libdexwrench_palm_direction.so in build-palm/plugins/ (C++20, PIC, linked to dexwrench::core).
dexwrench_add_external_plugin(NAME palm_direction SOURCES palm_direction.cc)

# `ctest` checks that dexwrench loads it.
enable_testing()
add_test(NAME palm_direction_loads COMMAND ${dexwrench_EXECUTABLE} plugins energy.palm_direction)
set_tests_properties(palm_direction_loads PROPERTIES
    ENVIRONMENT "DEXWRENCH_PLUGIN_PATH=${CMAKE_BINARY_DIR}/plugins"
    PASS_REGULAR_EXPRESSION "from .*/libdexwrench_palm_direction\\.so")
